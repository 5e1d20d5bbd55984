// Inline SVG charts for self-contained HTML reports: no scripts, no fonts, nothing fetched.
#pragma once
#include <string>
#include <vector>

namespace edgebench::reports {

// A histogram of `values` in `bins` equal bins over [lo, hi] (lo == hi: from the data).
std::string svg_histogram(const std::vector<double>& values, int bins, const std::string& title,
                          const std::string& x_label, double lo = 0, double hi = 0);

// Horizontal bars, one per label.
std::string svg_bars(const std::vector<std::string>& labels, const std::vector<double>& values, const std::string& title,
                     const std::string& unit);

std::string html_escape(const std::string& text);

}  // namespace edgebench::reports
