// The policy factory: policy.type → layout, θ_0, core, memory and cost.
#include "spsarl/policy/policy_type.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cores.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::policy {
namespace {

bool single_esn(const PolicyConfig& c) { return c.type == PolicyType::kEsn && c.deep.empty(); }

// The ESN part of the config, sized as the policy.
EsnConfig sized_esn(const PolicyConfig& c) {
  EsnConfig e = c.esn;
  e.n_inputs = c.n_inputs;
  e.n_outputs = c.n_outputs;
  return e;
}

int gates_of(PolicyType t) { return t == PolicyType::kGru ? 3 : t == PolicyType::kLstm ? 4 : 1; }

// Layer l's block name: W_x, W_x_1, W_x_2, ...
std::string layer_name(const char* base, int l) {
  std::string name(base);
  if (l > 0) name.append("_").append(std::to_string(l));
  return name;
}

void push(optim::BlockLayout& layout, std::string name, Eigen::Index rows, Eigen::Index cols) {
  const Eigen::Index offset = layout.empty() ? 0 : layout.back().offset + layout.back().size();
  layout.push_back({.name = std::move(name), .offset = offset, .rows = rows, .cols = cols});
}

rng::Stream init_stream(std::uint64_t seed, std::size_t block) {
  return rng::Stream(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kInit, .direction = block});
}

// Column-major U(-bound, bound) over the whole block.
void fill_uniform(Eigen::Ref<Eigen::VectorXd> block, double bound, rng::Stream& s) {
  for (Eigen::Index i = 0; i < block.size(); ++i) block[i] = s.uniform(-bound, bound);
}

// W_a: U[-0.5, 0.5) × scaling on the weights, the bias column (if any) zero.
void fill_readout(Eigen::Map<Eigen::MatrixXd> w_a, Eigen::Index weight_cols, double scaling, rng::Stream& s) {
  w_a.setZero();
  for (Eigen::Index j = 0; j < weight_cols; ++j)
    for (Eigen::Index i = 0; i < w_a.rows(); ++i) w_a(i, j) = s.uniform(-0.5, 0.5) * scaling;
}

}  // namespace

std::string_view to_string(PolicyType t) noexcept { return core::enum_name(t); }

PolicyType parse_policy_type(std::string_view name) { return core::parse_enum<PolicyType>(name, "policy type"); }

void check_policy_config(const PolicyConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("PolicyConfig: " + what); };
  if (c.n_inputs <= 0) fail("n_inputs must be > 0, got " + std::to_string(c.n_inputs));
  if (c.n_outputs <= 0) fail("n_outputs must be > 0, got " + std::to_string(c.n_outputs));
  switch (c.type) {
    case PolicyType::kEsn:
      check_esn_config(sized_esn(c));
      for (const EsnLayer& l : c.deep) {
        if (!(l.leaking_rate > 0.0 && l.leaking_rate <= 1.0))
          fail("a stacked reservoir's leaking_rate must be in (0, 1]");
        if (!(std::isfinite(l.spectral_radius) && l.spectral_radius >= 0.0))
          fail("a stacked reservoir's spectral_radius must be finite and >= 0");
      }
      return;
    case PolicyType::kGru:
    case PolicyType::kLstm:
    case PolicyType::kMlp:
      if (c.hidden_size <= 0) fail("hidden_size must be > 0, got " + std::to_string(c.hidden_size));
      if (c.layers <= 0) fail("layers must be > 0, got " + std::to_string(c.layers));
      if (!(std::isfinite(c.output_scaling) && c.output_scaling >= 0.0)) fail("output_scaling must be finite and >= 0");
      return;
    case PolicyType::kLinear:
      return;
  }
  fail("unknown policy type");
}

optim::BlockLayout policy_layout(const PolicyConfig& c) {
  check_policy_config(c);
  if (single_esn(c)) return esn_layout(sized_esn(c));
  optim::BlockLayout layout;
  const Eigen::Index n_in = c.n_inputs, n_out = c.n_outputs;
  switch (c.type) {
    case PolicyType::kEsn: {
      const Eigen::Index n = c.esn.reservoir_size;
      for (int l = 0; l <= static_cast<int>(c.deep.size()); ++l) {
        push(layout, layer_name("W_s", l), n, l == 0 ? n_in : n);
        push(layout, layer_name("W_h", l), n, n);
      }
      push(layout, "W_a", n_out, n * static_cast<Eigen::Index>(c.deep.size() + 1));
      break;
    }
    case PolicyType::kGru:
    case PolicyType::kLstm: {
      const Eigen::Index n = c.hidden_size, rows = gates_of(c.type) * n;
      for (int l = 0; l < c.layers; ++l) {
        push(layout, layer_name("W_x", l), rows, (l == 0 ? n_in : n) + 1);
        push(layout, layer_name("W_h", l), rows, n);
      }
      push(layout, "W_a", n_out, n + 1);
      break;
    }
    case PolicyType::kMlp: {
      const Eigen::Index n = c.hidden_size;
      for (int l = 0; l < c.layers; ++l) push(layout, layer_name("W_x", l), n, (l == 0 ? n_in : n) + 1);
      push(layout, "W_a", n_out, n + 1);
      break;
    }
    case PolicyType::kLinear:
      push(layout, "W_a", n_out, n_in + 1);
      break;
  }
  return layout;
}

Eigen::VectorXd policy_initial_theta(const PolicyConfig& c, std::uint64_t seed) {
  if (single_esn(c)) return initial_theta(sized_esn(c), seed);
  const optim::BlockLayout layout = policy_layout(c);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(optim::layout_size(layout));
  auto matrix = [&](std::size_t b) {
    return Eigen::Map<Eigen::MatrixXd>(theta.data() + layout[b].offset, layout[b].rows, layout[b].cols);
  };
  const std::size_t last = layout.size() - 1;  // W_a
  switch (c.type) {
    case PolicyType::kEsn:
      for (std::size_t l = 0; l <= c.deep.size(); ++l) {
        EsnConfig e = sized_esn(c);
        if (l > 0) e.leaking_rate = c.deep[l - 1].leaking_rate, e.spectral_radius = c.deep[l - 1].spectral_radius;
        initial_reservoir(matrix(2 * l), matrix(2 * l + 1), e, seed, 2 * l, 2 * l + 1);
      }
      break;
    case PolicyType::kGru:
    case PolicyType::kLstm: {
      const double bound = 1.0 / std::sqrt(static_cast<double>(c.hidden_size));
      for (std::size_t b = 0; b < last; ++b) {
        rng::Stream s = init_stream(seed, b);
        auto block = theta.segment(layout[b].offset, layout[b].size());
        fill_uniform(block, bound, s);
      }
      break;
    }
    case PolicyType::kMlp:
      for (std::size_t b = 0; b < last; ++b) {
        rng::Stream s = init_stream(seed, b);
        const double bound = 1.0 / std::sqrt(static_cast<double>(layout[b].cols - 1));
        auto block = theta.segment(layout[b].offset, layout[b].size());
        fill_uniform(block, bound, s);
      }
      break;
    case PolicyType::kLinear:
      return theta;  // zero, as ARS starts
  }
  rng::Stream s = init_stream(seed, last);
  const double scaling = c.type == PolicyType::kEsn ? c.esn.output_scaling : c.output_scaling;
  const Eigen::Index weight_cols = c.type == PolicyType::kEsn ? layout[last].cols : layout[last].cols - 1;
  fill_readout(matrix(last), weight_cols, scaling, s);
  return theta;
}

Eigen::Index fixed_part_size(const PolicyConfig& c) {
  const optim::BlockLayout layout = policy_layout(c);
  if (single_esn(c)) return layout[0].size() + layout[1].size();
  return optim::layout_size(layout);
}

std::unique_ptr<Core> make_core(const PolicyConfig& c) {
  check_policy_config(c);
  switch (c.type) {
    case PolicyType::kEsn:
      if (c.deep.empty()) return std::make_unique<Esn>(sized_esn(c));
      return std::make_unique<detail::DeepEsnCore>(c);
    case PolicyType::kGru:
      return std::make_unique<detail::GatedCore>(c, 3);
    case PolicyType::kLstm:
      return std::make_unique<detail::GatedCore>(c, 4);
    case PolicyType::kMlp:
      return std::make_unique<detail::MlpCore>(c);
    case PolicyType::kLinear:
      return std::make_unique<detail::LinearCore>(c);
  }
  throw std::invalid_argument("make_core: unknown policy type");
}

std::size_t policy_memory_bytes(const PolicyConfig& c) {
  if (single_esn(c)) return esn_memory_bytes(sized_esn(c));
  const auto d = static_cast<std::size_t>(optim::layout_size(policy_layout(c)));
  const std::size_t io = static_cast<std::size_t>(c.n_inputs + c.n_outputs);
  switch (c.type) {
    case PolicyType::kLinear:
      return sizeof(double) * (d + io + static_cast<std::size_t>(c.n_inputs));
    case PolicyType::kEsn: {
      const std::size_t states = static_cast<std::size_t>(c.esn.reservoir_size) * (c.deep.size() + 1);
      return sizeof(float) * (d + 2 * states + io) + sizeof(double) * (states + io);
    }
    default: {
      // Weights, plus per layer the pre-activations of x and h and the state and gate scratch.
      const auto n = static_cast<std::size_t>(c.hidden_size), layers = static_cast<std::size_t>(c.layers);
      const std::size_t scratch = layers * (2 * static_cast<std::size_t>(gates_of(c.type)) * n + 4 * n);
      return sizeof(float) * (d + scratch + io) + sizeof(double) * (n + io);
    }
  }
}

std::int64_t policy_step_macs(const PolicyConfig& c) {
  return static_cast<std::int64_t>(optim::layout_size(policy_layout(c)));  // one multiply-add per weight
}

}  // namespace spsarl::policy
