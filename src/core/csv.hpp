// CSV rows of numbers as printf's "%.<precision>g" writes them (twin of the rows of
// pinneck.io.csvformat.format_rows_python): values joined by ',' and every row ended by '\n';
// NaN as "nan", infinities as "inf" and "-inf" (Python's spelling).
#pragma once

#include <cstddef>
#include <string>

namespace pinneck {

// values(i, j) = data[i * row_stride + j * col_stride] (strides in elements).
std::string format_rows(const double* data, std::ptrdiff_t rows, std::ptrdiff_t cols,
                        std::ptrdiff_t row_stride, std::ptrdiff_t col_stride, int precision);

}  // namespace pinneck
