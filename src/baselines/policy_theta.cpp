// Every method's θ layout mapped onto the ESN's, block by block.
#include "spsarl/baselines/policy_theta.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace spsarl::baselines {
namespace {

std::string names_of(const optim::BlockLayout& l) {
  std::string s;
  for (const optim::Block& b : l) s += (s.empty() ? "" : ", ") + b.name;
  return s;
}

Eigen::Map<const Eigen::MatrixXd> view(const optim::Block& b, const Eigen::VectorXd& theta) {
  return {theta.data() + b.offset, b.rows, b.cols};
}

// The blocks of `layout` that make up W_a, stacked by rows.
std::vector<const optim::Block*> readout_blocks(const optim::BlockLayout& l) {
  std::vector<std::string> names;
  for (const optim::Block& b : l) names.push_back(b.name);
  using V = std::vector<std::string>;
  if (names == V{"W_s", "W_h", "W_a"} || names == V{"W_s", "W_h", "W_q"} ||
      names == V{"W_s", "W_h", "W_logits", "W_v"})
    return {&l[2]};
  if (names == V{"W_s", "W_h", "W_mu", "W_sd", "W_v"}) return {&l[2], &l[3]};
  for (const std::string& n : names)
    if (n.rfind("b_", 0) == 0)
      throw std::invalid_argument(fmt::format(
          "θ's blocks ({}) include a baseline readout bias ({}), which evaluate cannot act with "
          "yet; train the baseline with baseline.readout_bias = false to evaluate it",
          names_of(l), n));
  throw std::invalid_argument(
      fmt::format("θ's blocks ({}) are not a layout spsarl knows how to act with", names_of(l)));
}

}  // namespace

void esn_policy_theta(const optim::BlockLayout& layout, const Eigen::VectorXd& theta,
                      const optim::BlockLayout& esn, Eigen::VectorXd& out) {
  const std::vector<const optim::Block*> readout = readout_blocks(layout);
  if (theta.size() != optim::layout_size(layout))
    throw std::invalid_argument(fmt::format("θ has {} entries, its layout ({}) {}", theta.size(),
                                            names_of(layout), optim::layout_size(layout)));
  Eigen::Index rows = 0;
  for (const optim::Block* b : readout) rows += b->rows;
  const optim::Block& w_a = esn.at(2);
  bool fits = layout[0].rows == esn[0].rows && layout[0].cols == esn[0].cols &&
              layout[1].rows == esn[1].rows && layout[1].cols == esn[1].cols && rows == w_a.rows;
  for (const optim::Block* b : readout) fits &= b->cols == w_a.cols;
  if (!fits)
    throw std::invalid_argument(fmt::format(
        "θ's blocks ({}) do not have the shapes of the config's ESN", names_of(layout)));
  out.resize(optim::layout_size(esn));
  for (std::size_t i = 0; i < 2; ++i)
    out.segment(esn[i].offset, esn[i].size()) = theta.segment(layout[i].offset, layout[i].size());
  Eigen::Map<Eigen::MatrixXd> w(out.data() + w_a.offset, w_a.rows, w_a.cols);
  Eigen::Index row = 0;
  for (const optim::Block* b : readout) {
    w.middleRows(row, b->rows) = view(*b, theta);
    row += b->rows;
  }
}

}  // namespace spsarl::baselines
