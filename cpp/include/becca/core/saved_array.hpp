// An array as read from a saved state (an agent file, a pickle): its shape and its values in
// row-major order, exactly as the file held them. The parts' restore() functions check the
// shape and the values (a saved file is hostile input), so a reader only has to copy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace becca {

template <class T>
struct SavedArray {
  std::vector<std::size_t> shape;  // one entry per dimension
  std::vector<T> values;           // row-major; as many as the product of `shape`

  SavedArray() = default;
  // A 1-D array of `v`.
  explicit SavedArray(std::vector<T> v) : shape{v.size()}, values(std::move(v)) {}
  SavedArray(std::vector<std::size_t> s, std::vector<T> v) : shape(std::move(s)), values(std::move(v)) {}

  bool is_vector(std::size_t n) const { return shape.size() == 1 && shape[0] == n && values.size() == n; }
  bool is_matrix(std::size_t rows, std::size_t cols) const {
    return shape.size() == 2 && shape[0] == rows && shape[1] == cols && values.size() == rows * cols;
  }
};

}  // namespace becca
