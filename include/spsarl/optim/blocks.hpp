// The block layout of a flat parameter vector θ.
//
// The optimiser sees θ as one Eigen::VectorXd; the policy sees named matrices. A BlockLayout is
// the contract between them: block b occupies θ[offset, offset + rows*cols), stored column-major
// (Eigen's default), so `Eigen::Map<const Eigen::MatrixXd>(theta.data() + offset, rows, cols)`
// views it without a copy. For the ESN the blocks are, in order, W_s, W_h, W_a.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace spsarl::optim {

struct Block {
  std::string name;  ///< "W_s", "W_h", "W_a"
  Eigen::Index offset = 0;
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  [[nodiscard]] Eigen::Index size() const noexcept { return rows * cols; }
};

using BlockLayout = std::vector<Block>;

/// Total number of parameters of a layout.
inline Eigen::Index layout_size(const BlockLayout& layout) noexcept {
  Eigen::Index n = 0;
  for (const Block& b : layout) n += b.size();
  return n;
}

}  // namespace spsarl::optim
