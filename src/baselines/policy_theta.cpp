// Every method's θ layout mapped onto the policy that acts with it, block by block.
#include "spsarl/baselines/policy_theta.hpp"

#include <fmt/format.h>

#include <algorithm>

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

// The acting readouts of a layout: each W block with its bias block (null without a bias).
struct Readouts {
  std::vector<const optim::Block*> w, b;
  bool baseline = false;
};

Readouts readout_blocks(const optim::BlockLayout& l) {
  const auto unknown = [&] {
    return std::invalid_argument(
        fmt::format("θ's blocks ({}) are not a layout spsarl knows how to act with", names_of(l)));
  };
  if (l.size() < 3 || l[0].name != "W_s" || l[1].name != "W_h") throw unknown();
  // After W_s, W_h: readouts W_<x>, each followed by b_<x> with a bias.
  std::vector<std::string> names;
  Readouts r;
  std::size_t biases = 0;
  for (std::size_t i = 2; i < l.size(); ++i) {
    if (l[i].name.rfind("W_", 0) != 0) throw unknown();
    names.push_back(l[i].name.substr(2));
    const bool has_b = i + 1 < l.size() && l[i + 1].name == "b_" + names.back();
    if (has_b && (l[i + 1].rows != l[i].rows || l[i + 1].cols != 1)) throw unknown();
    if (names.back() != "v") {
      r.w.push_back(&l[i]);
      r.b.push_back(has_b ? &l[i + 1] : nullptr);
    }
    biases += has_b ? 1 : 0;
    i += has_b ? 1 : 0;
  }
  using V = std::vector<std::string>;
  const bool spsa = names == V{"a"};
  if (!spsa && names != V{"q"} && names != V{"logits", "v"} && names != V{"mu", "sd", "v"})
    throw unknown();
  if ((spsa && biases != 0) || (biases != 0 && biases != names.size())) throw unknown();
  r.baseline = !spsa;
  return r;
}

}  // namespace

ActingPolicy acting_policy(const optim::BlockLayout& layout, const Eigen::VectorXd& theta,
                           const optim::BlockLayout& esn) {
  // An SPSA θ of the config's policy, of any type: it acts as it was trained.
  const auto same = [](const optim::Block& a, const optim::Block& b) {
    return a.name == b.name && a.rows == b.rows && a.cols == b.cols;
  };
  if (layout.size() == esn.size() && std::equal(layout.begin(), layout.end(), esn.begin(), same)) {
    if (theta.size() != optim::layout_size(layout))
      throw std::invalid_argument(fmt::format("θ has {} entries, its layout ({}) {}", theta.size(),
                                              names_of(layout), optim::layout_size(layout)));
    return ActingPolicy{.esn_theta = theta, .readout = std::nullopt};
  }
  if (esn.size() != 3 || esn[0].name != "W_s")
    throw std::invalid_argument(fmt::format("θ's blocks ({}) are not the blocks of the config's policy ({})",
                                            names_of(layout), names_of(esn)));
  const Readouts readout = readout_blocks(layout);
  if (theta.size() != optim::layout_size(layout))
    throw std::invalid_argument(fmt::format("θ has {} entries, its layout ({}) {}", theta.size(),
                                            names_of(layout), optim::layout_size(layout)));
  Eigen::Index rows = 0;
  for (const optim::Block* b : readout.w) rows += b->rows;
  const optim::Block& w_a = esn.at(2);
  bool fits = layout[0].rows == esn[0].rows && layout[0].cols == esn[0].cols &&
              layout[1].rows == esn[1].rows && layout[1].cols == esn[1].cols && rows == w_a.rows;
  for (const optim::Block* b : readout.w) fits &= b->cols == w_a.cols;
  if (!fits)
    throw std::invalid_argument(fmt::format(
        "θ's blocks ({}) do not have the shapes of the config's ESN", names_of(layout)));
  ActingPolicy p;
  p.esn_theta.resize(optim::layout_size(esn));
  for (std::size_t i = 0; i < 2; ++i)
    p.esn_theta.segment(esn[i].offset, esn[i].size()) =
        theta.segment(layout[i].offset, layout[i].size());
  const bool bias = readout.b.front() != nullptr;
  // [W | b], the rows of each acting readout stacked in layout order (as the baselines' actor).
  Eigen::MatrixXd wb(w_a.rows, w_a.cols + (bias ? 1 : 0));
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < readout.w.size(); ++i) {
    const Eigen::Index n = readout.w[i]->rows;
    wb.block(row, 0, n, w_a.cols) = view(*readout.w[i], theta);
    if (bias) wb.block(row, w_a.cols, n, 1) = view(*readout.b[i], theta);
    row += n;
  }
  Eigen::Map<Eigen::MatrixXd>(p.esn_theta.data() + w_a.offset, w_a.rows, w_a.cols) =
      wb.leftCols(w_a.cols);
  if (readout.baseline) p.readout.emplace(std::move(wb), bias);
  return p;
}

}  // namespace spsarl::baselines
