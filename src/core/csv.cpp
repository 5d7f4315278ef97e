// CSV rows formatted with std::to_chars (csv.hpp): the same characters as printf's %.Ng.
#include "csv.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace pinneck {

std::string format_rows(const double* data, std::ptrdiff_t rows, std::ptrdiff_t cols,
                        std::ptrdiff_t row_stride, std::ptrdiff_t col_stride, int precision) {
  if (precision < 1 || precision > 17)
    throw std::invalid_argument("format_rows: precision must be 1..17");
  std::string out;
  out.reserve(static_cast<size_t>(rows * cols) * (precision + 8) + rows);
  char buf[64];
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    for (std::ptrdiff_t j = 0; j < cols; ++j) {
      if (j) out.push_back(',');
      const double x = data[i * row_stride + j * col_stride];
      if (x == 0.0) {  // half the values of a plane-locked run: no conversion
        out.append(std::signbit(x) ? "-0" : "0");
      } else if (std::isnan(x)) {
        out.append("nan");
      } else if (std::isinf(x)) {
        out.append(x > 0 ? "inf" : "-inf");
      } else {
        const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general,
                                     precision);
        if (r.ec != std::errc()) throw std::runtime_error("format_rows: to_chars failed");
        out.append(buf, r.ptr);
      }
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace pinneck
