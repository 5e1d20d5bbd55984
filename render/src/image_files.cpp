#include "image_files.h"

#include <Imath/half.h>
#include <OpenEXR/openexr.h>
#include <libdeflate.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace edgebench::render {
namespace {

// Both formats' deflate streams through libdeflate at level 2: on the 40 views of a corpus
// mesh (docs/BENCHMARKS.md) 1.1% more bytes than level 4 for 3% less CPU time of the whole
// render, about 3% more than level 6 (which was as small as zlib at level 6 and 1.7x as fast as
// zlib at level 4); level 1 is slower on the views' long zero runs.
constexpr int kDeflateLevel = 2;

// One compressor per thread (its tables are ~1 MB: allocated once, not per image).
libdeflate_compressor* thread_compressor() {
  struct Holder {
    libdeflate_compressor* c = libdeflate_alloc_compressor(kDeflateLevel);
    ~Holder() { libdeflate_free_compressor(c); }
  };
  thread_local Holder holder;
  if (!holder.c) throw std::bad_alloc();
  return holder.c;
}

// A zlib stream (RFC 1950) of `size` bytes appended to `out`. Compressed into a buffer of the
// thread first: growing `out` by the bound would zero a megabyte per image.
void append_zlib(const uint8_t* data, size_t size, std::vector<uint8_t>& out) {
  libdeflate_compressor* c = thread_compressor();
  thread_local std::vector<uint8_t> buffer;
  const size_t bound = libdeflate_zlib_compress_bound(c, size);
  if (buffer.size() < bound) buffer.resize(bound);
  const size_t n = libdeflate_zlib_compress(c, data, size, buffer.data(), buffer.size());
  if (n == 0) throw std::runtime_error("deflate failed");
  out.insert(out.end(), buffer.data(), buffer.data() + n);
}

void rename_into_place(const std::string& partial, const std::string& path) {
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error(path + ": cannot rename the finished image into place");
  }
}

void write_bytes(const std::string& path, const std::string& partial, const std::vector<uint8_t>& bytes) {
  FILE* f = std::fopen(partial.c_str(), "wb");
  const bool written = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (f && std::fclose(f) != 0) f = nullptr;
  if (!written || !f) {
    std::remove(partial.c_str());
    throw std::runtime_error(path + ": cannot write");
  }
  rename_into_place(partial, path);
}

void put_u32_be(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(uint8_t(v >> shift));
}

// A PNG chunk (ISO 15948 5.3): length, type, data, CRC-32 of type and data.
void put_png_chunk(std::vector<uint8_t>& out, const char type[5], const uint8_t* data, size_t size) {
  put_u32_be(out, uint32_t(size));
  const size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  put_u32_be(out, uint32_t(libdeflate_crc32(0, out.data() + at, size + 4)));
}

}  // namespace

// The PNG is framed here and compressed by libdeflate: libspng (which decodes our textures)
// compresses only through zlib, 1.7x slower at equal size. Every row uses the "up" filter:
// measured on real views, on textured renders 3x faster and half the bytes of no filter,
// on flat untextured renders about as fast and 25% larger (PNGs are a tenth of a view's bytes).
void write_png_file(const std::string& path, int width, int height, const uint8_t* rgba) {
  const size_t stride = 4 * size_t(width);
  // Reused per thread: no allocation per image.
  thread_local std::vector<uint8_t> filtered, png, idat;
  filtered.resize(size_t(height) * (stride + 1));
  for (size_t y = 0; y < size_t(height); ++y) {
    uint8_t* row = &filtered[y * (stride + 1)];
    const uint8_t* cur = rgba + y * stride;
    row[0] = 2;  // filter type Up: each byte minus the byte above it (0 above the first row)
    if (y == 0) std::memcpy(row + 1, cur, stride);
    else
      for (size_t i = 0; i < stride; ++i) row[1 + i] = uint8_t(cur[i] - cur[i - stride]);
  }
  png.assign({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
  std::vector<uint8_t> ihdr;
  put_u32_be(ihdr, uint32_t(width)), put_u32_be(ihdr, uint32_t(height));
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8-bit RGBA, deflate, adaptive filtering, no interlace
  put_png_chunk(png, "IHDR", ihdr.data(), ihdr.size());
  const uint8_t srgb = 0;  // perceptual intent: the colour values are sRGB
  put_png_chunk(png, "sRGB", &srgb, 1);
  idat.clear();
  append_zlib(filtered.data(), filtered.size(), idat);
  put_png_chunk(png, "IDAT", idat.data(), idat.size());
  put_png_chunk(png, "IEND", nullptr, 0);
  write_bytes(path, path + ".partial.png", png);
}

namespace {

// One EXR written through OpenEXR's core (C) API, which lets a chunk be written as given
// bytes. The image is stored in tiles of 32 x 32 pixels (every OpenEXR reader reads tiled
// files as it reads scanline ones): an all-zero tile (the background around the object, most
// of a view) compresses to the same bytes every time, so it is compressed once per file and
// copied after that. Measured on the 40 views of a corpus mesh (docs/BENCHMARKS.md): 20% less
// deflate work than 16-row scanline chunks, whose rows the background crosses, for 3% more
// bytes (the tiles' offsets and chunk headers).
struct ExrWriter {
  exr_context_t ctx = nullptr;
  std::string error;
  std::vector<uint8_t> zero_chunk;  // the bytes written for a full tile of background pixels
  bool capture = false;
  std::vector<uint8_t> predicted, compressed;  // the compress step's buffers, reused per chunk
  std::vector<uint8_t>* file = nullptr;        // the whole file, written at once (a system call per tile cost more than the tiles saved)
  bool stored = false;                         // the chunk is written uncompressed (ZIP would not shrink it)

  static void on_error(exr_const_context_t ctx, exr_result_t code, const char* message) {
    void* user = nullptr;
    exr_get_user_data(ctx, &user);
    auto* self = static_cast<ExrWriter*>(user);
    if (self && self->error.empty()) self->error = message ? message : exr_get_default_error_message(code);
  }
  // The compress step of OpenEXR's ZIP (the format's, as OpenEXR reads it): the chunk's bytes
  // split into even and odd halves, each byte replaced by its difference to the one before
  // (+128), then one zlib stream; here deflated by libdeflate, which OpenEXR 3.1 does not use.
  static exr_result_t compress_zip(exr_encode_pipeline_t* e) {
    auto* self = static_cast<ExrWriter*>(e->encoding_user_data);
    const auto* in = static_cast<const uint8_t*>(e->packed_buffer);
    const size_t n = e->packed_bytes, half = (n + 1) / 2;
    self->predicted.resize(n);
    uint8_t* out = self->predicted.data();
    // Split and difference in one pass, as plain loops over the input (they vectorize): out[j]
    // = split[j] - split[j - 1] + 128 with split = in[0], in[2], ..., in[1], in[3], ...
    if (n > 0) out[0] = in[0];
    for (size_t j = 1; j < half; ++j) out[j] = uint8_t(in[2 * j] - in[2 * j - 2] + 128);
    if (n > 1) out[half] = uint8_t(in[1] - in[2 * (half - 1)] + 128);
    for (size_t k = 1; k < n / 2; ++k) out[half + k] = uint8_t(in[2 * k + 1] - in[2 * k - 1] + 128);
    self->compressed.clear();
    try {
      append_zlib(out, n, self->compressed);
    } catch (const std::exception&) {
      return EXR_ERR_OUT_OF_MEMORY;
    }
    self->stored = self->compressed.size() >= n;  // a chunk as long as its pixels is read as stored
    e->compressed_bytes = self->stored ? n : self->compressed.size();
    return EXR_ERR_SUCCESS;
  }
  // The stream's write: into `file` at `offset`.
  static int64_t write_at(exr_const_context_t, void* user, const void* data, uint64_t size, uint64_t offset, exr_stream_error_func_ptr_t) {
    std::vector<uint8_t>& file = *static_cast<ExrWriter*>(user)->file;
    if (file.size() < offset + size) file.resize(offset + size);
    std::memcpy(file.data() + offset, data, size);
    return int64_t(size);
  }
  // The write step: our compressed bytes (or the packed ones), keeping a copy when asked.
  static exr_result_t write_chunk(exr_encode_pipeline_t* e) {
    auto* self = static_cast<ExrWriter*>(e->encoding_user_data);
    const bool packed = self->stored;
    const uint8_t* data = packed ? static_cast<const uint8_t*>(e->packed_buffer) : self->compressed.data();
    const uint64_t size = packed ? e->packed_bytes : self->compressed.size();
    if (self->capture) self->zero_chunk.assign(data, data + size);
    return exr_write_tile_chunk(self->ctx, e->part_index, e->chunk.start_x, e->chunk.start_y, 0, 0, data, size);
  }
  ~ExrWriter() {
    if (ctx) exr_finish(&ctx);
  }
};

void check_exr(exr_result_t r, const ExrWriter& w, const char* step) {
  if (r != EXR_ERR_SUCCESS) throw std::runtime_error(std::string(step) + ": " + (w.error.empty() ? exr_get_default_error_message(r) : w.error));
}

constexpr int kExrTile = 32;

// Whether `rows` rows of `bytes` bytes each, `row` bytes apart, all equal `pattern` (one row of
// background pixels, `bytes` long).
bool all_background(const uint8_t* p, int rows, size_t bytes, size_t row, const uint8_t* pattern) {
  for (int r = 0; r < rows; ++r, p += row)
    if (std::memcmp(p, pattern, bytes) != 0) return false;
  return true;
}

// Encodes and writes tile (tx, ty) (`first` points at its first pixel).
void write_exr_tile(ExrWriter& w, int part, int tx, int ty, const uint8_t* first, size_t element, size_t row, bool capture) {
  exr_chunk_info_t chunk;
  exr_encode_pipeline_t encode;
  check_exr(exr_write_tile_chunk_info(w.ctx, part, tx, ty, 0, 0, &chunk), w, "write");
  check_exr(exr_encoding_initialize(w.ctx, part, &chunk, &encode), w, "encode");
  static const char kOrder[] = "RGBA";  // the channels' order in our pixels (the file lists them sorted)
  for (int c = 0; c < encode.channel_count; ++c) {
    exr_coding_channel_info_t& ch = encode.channels[c];
    ch.encode_from_ptr = first + size_t(std::strchr(kOrder, ch.channel_name[0]) - kOrder) * element;
    ch.user_pixel_stride = int32_t(4 * element);
    ch.user_line_stride = int32_t(row);
    ch.user_data_type = ch.data_type;
    ch.user_bytes_per_element = int16_t(element);
  }
  exr_result_t r = exr_encoding_choose_default_routines(w.ctx, part, &encode);
  encode.encoding_user_data = &w;
  encode.compress_fn = &ExrWriter::compress_zip;
  encode.write_fn = &ExrWriter::write_chunk;
  w.capture = capture;
  if (r == EXR_ERR_SUCCESS) r = exr_encoding_run(w.ctx, part, &encode);
  exr_encoding_destroy(w.ctx, &encode);
  w.capture = false;
  check_exr(r, w, "encode");
}

void write_exr_parts(ExrWriter& w, const std::string& partial, int width, int height, const uint8_t* pixels, bool half,
                     const uint8_t* background_row) {
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = &ExrWriter::on_error;
  init.user_data = &w;
  init.write_fn = &ExrWriter::write_at;
  check_exr(exr_start_write(&w.ctx, partial.c_str(), EXR_WRITE_FILE_DIRECTLY, &init), w, "open");
  int part = 0;
  check_exr(exr_add_part(w.ctx, "", EXR_STORAGE_TILED, &part), w, "part");
  check_exr(exr_initialize_required_attr_simple(w.ctx, part, width, height, EXR_COMPRESSION_ZIP), w, "header");
  check_exr(exr_set_tile_descriptor(w.ctx, part, kExrTile, kExrTile, EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN), w, "tiles");
  for (const char* name : {"A", "B", "G", "R"})
    check_exr(exr_add_channel(w.ctx, part, name, half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1), w, "channel");
  check_exr(exr_write_header(w.ctx), w, "header");
  const size_t element = half ? 2 : 4, pixel = 4 * element, row = pixel * size_t(width);
  for (int ty = 0; ty * kExrTile < height; ++ty)
    for (int tx = 0; tx * kExrTile < width; ++tx) {
      const int x0 = tx * kExrTile, y0 = ty * kExrTile;
      const uint8_t* first = pixels + size_t(y0) * row + size_t(x0) * pixel;
      const bool zero = x0 + kExrTile <= width && y0 + kExrTile <= height && all_background(first, kExrTile, kExrTile * pixel, row, background_row);
      if (zero && !w.zero_chunk.empty())
        check_exr(exr_write_tile_chunk(w.ctx, part, tx, ty, 0, 0, w.zero_chunk.data(), w.zero_chunk.size()), w, "write");
      else
        write_exr_tile(w, part, tx, ty, first, element, row, zero);
    }
  exr_context_t done = w.ctx;
  w.ctx = nullptr;
  check_exr(exr_finish(&done), w, "close");
}

}  // namespace

void write_exr_file(const std::string& path, int width, int height, const float* rgba, bool half, const float background[4]) {
  const float zero[4] = {0, 0, 0, 0};
  const float* b = background ? background : zero;
  const bool substitute = std::memcmp(b, zero, sizeof zero) != 0;
  const size_t values = size_t(width) * size_t(height) * 4;
  thread_local std::vector<uint16_t> halves;
  thread_local std::vector<float> floats;
  const auto* pixels = reinterpret_cast<const uint8_t*>(rgba);
  if (half) {  // one pass: all-zero pixels become the background, the rest is rounded to half
    uint16_t b16[4];
    for (int c = 0; c < 4; ++c) b16[c] = imath_float_to_half(b[c]);
    halves.resize(values);
    for (size_t i = 0; i < values; i += 4)
      if (substitute && rgba[i] == 0 && rgba[i + 1] == 0 && rgba[i + 2] == 0 && rgba[i + 3] == 0)
        std::memcpy(&halves[i], b16, sizeof b16);
      else
        for (size_t c = 0; c < 4; ++c) halves[i + c] = imath_float_to_half(rgba[i + c]);
    pixels = reinterpret_cast<const uint8_t*>(halves.data());
  } else if (substitute) {
    floats.assign(rgba, rgba + values);
    for (size_t i = 0; i < values; i += 4)
      if (floats[i] == 0 && floats[i + 1] == 0 && floats[i + 2] == 0 && floats[i + 3] == 0) std::memcpy(&floats[i], b, 4 * sizeof(float));
    pixels = reinterpret_cast<const uint8_t*>(floats.data());
  }
  // One tile row of the background pixel, as stored.
  uint8_t background_row[kExrTile * 16];
  for (int x = 0; x < kExrTile; ++x)
    for (int c = 0; c < 4; ++c)
      if (half) {
        const uint16_t h = imath_float_to_half(b[c]);
        std::memcpy(background_row + (size_t(x) * 4 + size_t(c)) * 2, &h, 2);
      } else {
        std::memcpy(background_row + (size_t(x) * 4 + size_t(c)) * 4, &b[c], 4);
      }
  const std::string partial = path + ".partial.exr";
  thread_local std::vector<uint8_t> file;
  file.clear();
  ExrWriter writer;
  writer.file = &file;
  try {
    write_exr_parts(writer, partial, width, height, pixels, half, background_row);
  } catch (const std::exception& e) {
    exr_context_t open = writer.ctx;
    writer.ctx = nullptr;
    if (open) exr_finish(&open);
    throw std::runtime_error(path + ": cannot write the EXR (" + e.what() + ")");
  }
  write_bytes(path, partial, file);
}


}  // namespace edgebench::render
