#include "edgebench/load/load_isolated.h"
#include "edgebench/load/wire.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace edgebench {
namespace {

using wire::Reader;
using wire::Writer;

// A request is [path][kind] and, for a task, [task bytes]; a reply is [status][size][payload].
enum RequestKind : uint8_t { load_plain = 0, load_with_attributes = 1, run_task_request = 2 };

std::string encode_mesh(const Mesh& m) {
  Writer w;
  w.put(m.positions), w.put(m.faces), w.put(m.normals), w.put(m.uvs), w.put(m.colors), w.put(m.face_material);
  w.put(uint64_t(m.materials.size()));
  for (const Material& x : m.materials) w.put(x.base_color), w.put(x.base_color_texture), w.put(x.texture_file), w.put(x.texture_image), w.put(x.metallic), w.put(x.roughness);
  w.put(uint64_t(m.images.size()));
  for (const EncodedImage& x : m.images) w.put(x.format), w.put(x.bytes);
  w.put(uint64_t(m.notes.size()));
  for (const std::string& x : m.notes) w.put(x);
  return std::move(w.bytes);
}

Mesh decode_mesh(const std::string& bytes) {
  Reader r{bytes};
  Mesh m;
  r.get(m.positions), r.get(m.faces), r.get(m.normals), r.get(m.uvs), r.get(m.colors), r.get(m.face_material);
  m.materials.resize(r.count());
  for (Material& x : m.materials) r.get(x.base_color), r.get(x.base_color_texture), r.get(x.texture_file), r.get(x.texture_image), r.get(x.metallic), r.get(x.roughness);
  m.images.resize(r.count());
  for (EncodedImage& x : m.images) r.get(x.format), r.get(x.bytes);
  m.notes.resize(r.count());
  for (std::string& x : m.notes) r.get(x);
  return m;
}

// --- socket I/O ---

bool send_all(int fd, const std::string& bytes) {
  for (size_t sent = 0; sent < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += size_t(n);
  }
  return true;
}

enum class Received { ok, closed, timed_out };

// Reads exactly `n` bytes before `deadline` (none: wait forever).
Received recv_all(int fd, char* out, size_t n, const std::chrono::steady_clock::time_point* deadline) {
  for (size_t got = 0; got < n;) {
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) return Received::timed_out;
      pollfd p{fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, int(std::min<long long>(left, 1 << 30)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) return Received::timed_out;
    }
    const ssize_t k = ::recv(fd, out + got, n - got, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return Received::closed;
    got += size_t(k);
  }
  return Received::ok;
}

struct Helper {
  pid_t pid = -1;
  int fd = -1;
};

// The helper's environment: ours, with glibc's malloc asked to back its heap by transparent
// huge pages. assimp's OBJ importer fills a 16 MB buffer per file; each helper's first one
// costs 4096 page faults in 4 KB pages, ~50 ms in a VM, and later ones miss the TLB 4096
// times per pass. A GLIBC_TUNABLES the user set is kept (ours is appended).
std::vector<std::string> helper_environment() {
  const std::string tunable = "glibc.malloc.hugetlb=1";
  std::vector<std::string> env;
  bool have_tunables = false;
  for (char** e = environ; *e; ++e) {
    std::string entry = *e;
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) {
      have_tunables = true;
      if (entry.find("glibc.malloc.hugetlb") == std::string::npos)
        entry += (entry.size() > 15 ? ":" : "") + tunable;
    }
    env.push_back(std::move(entry));
  }
  if (!have_tunables) env.push_back("GLIBC_TUNABLES=" + tunable);
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

Helper spawn_helper(const IsolationOptions& o) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw std::runtime_error(std::string("cannot create a socket for the loader helper: ") + std::strerror(errno));
  std::vector<std::string> args = o.worker_command;
  args.push_back("--memory-limit-mb");
  args.push_back(std::to_string(o.memory_limit_mb));
  std::vector<std::string> env = helper_environment();
  std::vector<char*> argv = c_strings(args), envp = c_strings(env);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, sv[1], 0);  // dup2 clears close-on-exec on 0 and 1
  posix_spawn_file_actions_adddup2(&actions, sv[1], 1);
  Helper h;
  const int error = ::posix_spawn(&h.pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(sv[1]);
  if (error != 0) {
    ::close(sv[0]);
    throw std::runtime_error("cannot start the loader helper " + args[0] + ": " + std::strerror(error));
  }
  h.fd = sv[0];
  return h;
}

// Ends a helper and says how it ended ("" when it exited cleanly).
std::string reap(Helper& h, bool kill_first, int* exit_code = nullptr) {
  if (kill_first) ::kill(h.pid, SIGKILL);
  ::close(h.fd);
  int status = 0;
  while (::waitpid(h.pid, &status, 0) < 0 && errno == EINTR) {
  }
  h = {};
  if (WIFSIGNALED(status)) return "the loader helper crashed (signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) + ")";
  if (exit_code) *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) return "exited with code " + std::to_string(WEXITSTATUS(status));
  return "";
}

}  // namespace

struct MeshLoader::Pool {
  IsolationOptions options;
  std::mutex mutex;
  std::vector<Helper> idle;

  Helper borrow() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!idle.empty()) {
        Helper h = idle.back();
        idle.pop_back();
        return h;
      }
    }
    return spawn_helper(options);
  }
  void give_back(Helper h) {
    std::lock_guard<std::mutex> lock(mutex);
    idle.push_back(h);
  }
  ~Pool() {
    for (Helper& h : idle) reap(h, false);  // end of input: the helper's loop returns
  }
};

MeshLoader::MeshLoader(IsolationOptions options) {
  if (!options.worker_command.empty()) {
    pool_ = std::make_unique<Pool>();
    pool_->options = std::move(options);
  }
}
MeshLoader::~MeshLoader() = default;
bool MeshLoader::isolated() const { return pool_ != nullptr; }

void MeshLoader::start_helpers(size_t count) const {
  if (!pool_) return;
  std::lock_guard<std::mutex> lock(pool_->mutex);
  while (pool_->idle.size() < count) pool_->idle.push_back(spawn_helper(pool_->options));
}

std::string MeshLoader::exchange(const std::string& path, const std::string& request, const char* activity) const {
  Helper h = pool_->borrow();
  if (!send_all(h.fd, request)) {
    reap(h, true);  // it died while idle: one fresh helper, once
    h = spawn_helper(pool_->options);
    if (!send_all(h.fd, request)) throw std::runtime_error(path + ": cannot talk to the loader helper (it " + reap(h, true) + ")");
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                std::chrono::duration<double>(pool_->options.time_budget_s));
  char header[9];
  Received got = recv_all(h.fd, header, sizeof header, &deadline);
  std::string payload;
  if (got == Received::ok) {
    uint64_t size = 0;
    std::memcpy(&size, header + 1, sizeof size);
    payload.resize(size);
    got = recv_all(h.fd, payload.data(), size, &deadline);
  }
  if (got == Received::timed_out) {
    reap(h, true);
    throw MeshError(path + ": " + activity + " exceeded the time budget of " + std::to_string(pool_->options.time_budget_s) + " s (helper stopped)");
  }
  if (got == Received::closed) {
    int code = 0;
    const std::string how = reap(h, false, &code);
    // A signal is the input's doing; an exit code is not (no input makes the helper exit): the
    // helper is broken (wrong binary, cannot map memory), and every input would fail alike.
    if (code != 0) throw std::runtime_error("the loader helper " + pool_->options.worker_command[0] + " " + how + " before replying");
    throw MeshError(path + ": " + (how.empty() ? "the loader helper ended without a reply" : how + " while " + activity));
  }
  pool_->give_back(h);
  if (header[0] != 0) throw MeshError(payload);
  return payload;
}

Mesh MeshLoader::load(const std::string& path, const LoadOptions& options) const {
  if (!pool_) return load_mesh(path, options);
  Writer request;
  request.put(path), request.put(uint8_t(options.keep_attributes ? load_with_attributes : load_plain));
  request.put(uint64_t(options.max_declared_faces));
  const std::string payload = exchange(path, request.bytes, "loading");
  try {
    return decode_mesh(payload);
  } catch (const std::runtime_error& e) {
    throw MeshError(path + ": " + e.what());
  }
}

std::string MeshLoader::run_task(const std::string& path, const std::string& task) const {
  if (!pool_) throw std::logic_error("MeshLoader::run_task needs helpers");
  Writer request;
  request.put(path), request.put(uint8_t(run_task_request)), request.put(task);
  return exchange(path, request.bytes, "loading and processing");
}

namespace {

// Test hook (tests/test_prep.cpp): EDGEBENCH_LOAD_WORKER_FAULT=crash:TEXT or hang:TEXT makes
// the helper crash or hang on paths containing TEXT, so the isolation is tested with real
// signals and timeouts without shipping a file that crashes a particular assimp version.
void injected_fault(const std::string& path) {
  const char* fault = std::getenv("EDGEBENCH_LOAD_WORKER_FAULT");
  if (!fault) return;
  const std::string f = fault;
  const size_t colon = f.find(':');
  if (colon == std::string::npos || path.find(f.substr(colon + 1)) == std::string::npos) return;
  if (f.compare(0, colon, "crash") == 0) ::raise(SIGSEGV);
  if (f.compare(0, colon, "hang") == 0) std::this_thread::sleep_for(std::chrono::hours(1));
}

// One request's reply payload; throws what load_mesh or the task throws.
std::string serve(const std::string& path, uint8_t kind, uint64_t max_declared_faces, const std::string& task,
                  const HelperTask& run) {
  injected_fault(path);
  if (kind == run_task_request) return run(task);
  return encode_mesh(load_mesh(path, {.keep_attributes = kind == load_with_attributes, .max_declared_faces = max_declared_faces}));
}

}  // namespace

int run_load_worker(int in_fd, int out_fd, size_t memory_limit_mb, const HelperTask& run) {
#if defined(__SANITIZE_ADDRESS__)
  memory_limit_mb = 0;  // AddressSanitizer reserves terabytes of address space for its shadow
#endif
  if (memory_limit_mb > 0) {
    const rlimit limit{rlim_t(memory_limit_mb) << 20, rlim_t(memory_limit_mb) << 20};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  enum Got { end_of_input, got_string, malformed };
  auto read_string = [&](std::string& s, uint64_t max_size) {
    uint64_t size = 0;
    if (recv_all(in_fd, reinterpret_cast<char*>(&size), sizeof size, nullptr) != Received::ok) return end_of_input;
    if (size > max_size) return malformed;  // not a request
    s.resize(size);
    return recv_all(in_fd, s.data(), size, nullptr) == Received::ok ? got_string : malformed;
  };
  for (std::string path, task;;) {
    uint8_t kind = 0;
    const Got got = read_string(path, 1 << 20);
    if (got != got_string) return got == end_of_input ? 0 : 2;
    if (recv_all(in_fd, reinterpret_cast<char*>(&kind), 1, nullptr) != Received::ok) return 2;
    if (kind == run_task_request && (!run || read_string(task, 64 << 20) != got_string)) return 2;  // not ours
    uint64_t max_declared_faces = 0;
    if (kind != run_task_request &&
        recv_all(in_fd, reinterpret_cast<char*>(&max_declared_faces), sizeof max_declared_faces, nullptr) != Received::ok)
      return 2;
    uint8_t status = 0;
    std::string payload;
    try {
      payload = serve(path, kind, max_declared_faces, task, run);
    } catch (const MeshError& e) {
      status = 1, payload = e.what();
    } catch (const std::bad_alloc&) {
      status = 1, payload = path + ": ran out of memory (loader helper limit " + std::to_string(memory_limit_mb) + " MB)";
    } catch (const std::exception& e) {
      status = 1, payload = path + ": " + e.what();
    }
    std::string reply(1, char(status));
    const uint64_t n = payload.size();
    reply.append(reinterpret_cast<const char*>(&n), sizeof n);
    reply += payload;
    if (!send_all(out_fd, reply)) return 0;
  }
}

}  // namespace edgebench
