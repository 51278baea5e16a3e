// Tests of the policy types (policy/policy_type.hpp): each core's step against a reference
// written from its equations in plain double loops (and worked one-unit examples computed by
// hand, with Python's math module), the layouts and their block order, the keyed θ_0, no
// allocation per step in the rollout, and the memory figure.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../support/counting_new.hpp"
#include "fake_env.hpp"
#include "spsarl/policy/policy_type.hpp"
#include "spsarl/policy/rollout.hpp"

namespace spsarl::policy {
namespace {

using Vec = std::vector<double>;

std::span<const double> as_span(const Eigen::VectorXd& v) { return {v.data(), static_cast<std::size_t>(v.size())}; }

double sigmoid(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// Block b of θ as a column-major matrix accessor.
struct BlockView {
  const double* data;
  Eigen::Index rows, cols;
  double operator()(Eigen::Index i, Eigen::Index j) const { return data[j * rows + i]; }
};
BlockView view(const Eigen::VectorXd& theta, const optim::Block& b) {
  return {theta.data() + b.offset, b.rows, b.cols};
}

// The reference of every type: the equations of policy_type.hpp in double, one scalar at a time.
class Reference {
 public:
  Reference(const PolicyConfig& c, const Eigen::VectorXd& theta) : c_(c), theta_(theta), layout_(policy_layout(c)) {
    const int count = c.type == PolicyType::kEsn ? static_cast<int>(c.deep.size()) + 1 : c.layers;
    const int n = c.type == PolicyType::kEsn ? c.esn.reservoir_size : c.hidden_size;
    h_.assign(static_cast<std::size_t>(count), Vec(static_cast<std::size_t>(n), 0.0));
    cell_ = h_;
  }

  Vec step(const Vec& s) {
    switch (c_.type) {
      case PolicyType::kLinear:
        return readout(s, 0, true);
      case PolicyType::kMlp: {
        Vec x = s;
        for (std::size_t l = 0; l < h_.size(); ++l)
          x = dense(view(theta_, layout_[l]), x, true, [](double v) { return std::tanh(v); });
        return readout(x, layout_.size() - 1, true);
      }
      case PolicyType::kGru:
      case PolicyType::kLstm: {
        Vec x = s;
        for (std::size_t l = 0; l < h_.size(); ++l) {
          gated(l, x);
          x = h_[l];
        }
        return readout(x, layout_.size() - 1, true);
      }
      case PolicyType::kEsn: {
        Vec x = s, all;
        for (std::size_t l = 0; l < h_.size(); ++l) {
          const double beta = l == 0 ? c_.esn.leaking_rate : c_.deep[l - 1].leaking_rate;
          const BlockView w_s = view(theta_, layout_[2 * l]), w_h = view(theta_, layout_[2 * l + 1]);
          Vec next(h_[l].size());
          for (Eigen::Index i = 0; i < w_s.rows; ++i) {
            double pre = 0.0;
            for (Eigen::Index j = 0; j < w_s.cols; ++j) pre += w_s(i, j) * x[static_cast<std::size_t>(j)];
            for (Eigen::Index j = 0; j < w_h.cols; ++j) pre += w_h(i, j) * h_[l][static_cast<std::size_t>(j)];
            next[static_cast<std::size_t>(i)] = (1 - beta) * h_[l][static_cast<std::size_t>(i)] + beta * std::tanh(pre);
          }
          h_[l] = next;
          x = next;
          all.insert(all.end(), next.begin(), next.end());
        }
        return readout(all, layout_.size() - 1, false);
      }
    }
    return {};
  }

 private:
  template <class F>
  static Vec dense(const BlockView& w, const Vec& x, bool bias, F f) {
    Vec out(static_cast<std::size_t>(w.rows));
    for (Eigen::Index i = 0; i < w.rows; ++i) {
      double v = bias ? w(i, w.cols - 1) : 0.0;
      for (std::size_t j = 0; j < x.size(); ++j) v += w(i, static_cast<Eigen::Index>(j)) * x[j];
      out[static_cast<std::size_t>(i)] = f(v);
    }
    return out;
  }
  Vec readout(const Vec& f, std::size_t block, bool bias) const {
    return dense(view(theta_, layout_[block]), f, bias, [](double v) { return v; });
  }
  void gated(std::size_t l, const Vec& x) {
    const BlockView w_x = view(theta_, layout_[2 * l]), w_h = view(theta_, layout_[2 * l + 1]);
    const std::size_t n = h_[l].size();
    const int gates = c_.type == PolicyType::kGru ? 3 : 4;
    std::vector<Vec> gx(static_cast<std::size_t>(gates), Vec(n)), gh = gx;
    for (int g = 0; g < gates; ++g)
      for (std::size_t i = 0; i < n; ++i) {
        const auto row = static_cast<Eigen::Index>(static_cast<std::size_t>(g) * n + i);
        double a = w_x(row, w_x.cols - 1), b = 0.0;
        for (std::size_t j = 0; j < x.size(); ++j) a += w_x(row, static_cast<Eigen::Index>(j)) * x[j];
        for (std::size_t j = 0; j < n; ++j) b += w_h(row, static_cast<Eigen::Index>(j)) * h_[l][j];
        gx[static_cast<std::size_t>(g)][i] = a, gh[static_cast<std::size_t>(g)][i] = b;
      }
    for (std::size_t i = 0; i < n; ++i) {
      if (gates == 3) {
        const double z = sigmoid(gx[0][i] + gh[0][i]), r = sigmoid(gx[1][i] + gh[1][i]);
        const double cand = std::tanh(gx[2][i] + r * gh[2][i]);
        h_[l][i] = (1 - z) * cand + z * h_[l][i];
      } else {
        const double in = sigmoid(gx[0][i] + gh[0][i]), f = sigmoid(gx[1][i] + gh[1][i]);
        const double g = std::tanh(gx[2][i] + gh[2][i]), o = sigmoid(gx[3][i] + gh[3][i]);
        cell_[l][i] = f * cell_[l][i] + in * g;
        h_[l][i] = o * std::tanh(cell_[l][i]);
      }
    }
  }

  PolicyConfig c_;
  Eigen::VectorXd theta_;
  optim::BlockLayout layout_;
  std::vector<Vec> h_, cell_;
};

PolicyConfig sized(PolicyType type, int inputs, int outputs, int hidden = 32) {
  PolicyConfig c;
  c.type = type, c.n_inputs = inputs, c.n_outputs = outputs, c.hidden_size = hidden;
  return c;
}

PolicyConfig config_of(PolicyType type, int layers) {
  PolicyConfig c = sized(type, 3, 2, 5);
  c.layers = layers;
  c.output_scaling = 0.8;
  c.esn = EsnConfig{.n_inputs = 3,
                    .n_outputs = 2,
                    .reservoir_size = 6,
                    .input_connectivity = 1.0,
                    .reservoir_connectivity = 0.5,
                    .leaking_rate = 0.4,
                    .output_scaling = 0.8};
  if (type == PolicyType::kEsn && layers > 1) c.deep = {EsnLayer{.leaking_rate = 0.7, .spectral_radius = 1.2}};
  return c;
}

std::string name_of(const PolicyConfig& c) {
  return std::string(to_string(c.type)) + (c.deep.empty() ? "" : " (deep)") + " layers " + std::to_string(c.layers);
}

TEST(PolicyTypes, StepMatchesTheDoubleReference) {
  for (const auto type : {PolicyType::kGru, PolicyType::kLstm, PolicyType::kMlp, PolicyType::kLinear, PolicyType::kEsn})
    for (const int layers : {1, 2}) {
      const PolicyConfig c = config_of(type, layers);
      Eigen::VectorXd theta = policy_initial_theta(c, 9);
      // A θ away from θ_0's structure (linear starts at zero): every weight and bias matters.
      rng::Stream s(rng::Key{.run_seed = 4});
      for (Eigen::Index i = 0; i < theta.size(); ++i) theta[i] += s.uniform(-0.3, 0.3);
      const std::unique_ptr<Core> core = make_core(c);
      core->set_theta(as_span(theta));
      core->reset();
      Reference ref(c, theta);
      for (int t = 0; t < 50; ++t) {
        const Vec x{std::sin(0.3 * t), std::cos(0.7 * t), 0.5 - 0.02 * t};
        const Vec want = ref.step(x);
        const std::span<const double> got = core->step(x);
        ASSERT_EQ(got.size(), want.size());
        // Float storage: θ rounds at 6e-8 relative, tanh to ~1e-7; the readouts are O(1).
        for (std::size_t i = 0; i < want.size(); ++i)
          ASSERT_NEAR(got[i], want[i], type == PolicyType::kLinear ? 1e-12 : 2e-5) << name_of(c) << " step " << t;
      }
    }
}

// One GRU unit, worked by hand: W_x = [0.5 0.1; -0.5 0.2; 1.0 -0.1] (z, r, n rows; bias last),
// W_h = [0.3; 0.4; -0.6], W_a = [2.0 0.5]; inputs 1.0 then -0.5.
//   z1 = σ(0.6) = 0.645656, r1 = σ(-0.3), n1 = tanh(0.9) = 0.716298, h1 = (1 - z1) n1 = 0.253816
//   y1 = 2 h1 + 0.5 = 1.007631 ...
TEST(PolicyTypes, WorkedGruAndLstmUnits) {
  PolicyConfig c = sized(PolicyType::kGru, 1, 1, 1);
  const Eigen::VectorXd gru =
      (Eigen::VectorXd(11) << 0.5, -0.5, 1.0, 0.1, 0.2, -0.1, 0.3, 0.4, -0.6, 2.0, 0.5).finished();
  auto core = make_core(c);
  core->set_theta(as_span(gru));
  core->reset();
  EXPECT_NEAR(core->step(Vec{1.0})[0], 1.0076312663378362, 1e-6);
  EXPECT_NEAR(core->features()[0], 0.2538156331689181, 1e-6);
  EXPECT_NEAR(core->step(Vec{-0.5})[0], 0.11999672102501208, 1e-6);
  // LSTM: W_x = [0.5 0.1; -0.5 0.2; 1.0 -0.1; 0.8 0] (i, f, g, o), W_h = [0.3; 0.4; -0.6; 0.2].
  c.type = PolicyType::kLstm;
  const Eigen::VectorXd lstm =
      (Eigen::VectorXd(14) << 0.5, -0.5, 1.0, 0.8, 0.1, 0.2, -0.1, 0.0, 0.3, 0.4, -0.6, 0.2, 2.0, 0.5).finished();
  core = make_core(c);
  core->set_theta(as_span(lstm));
  core->reset();
  EXPECT_NEAR(core->step(Vec{1.0})[0], 1.0962830414362394, 1e-6);
  EXPECT_NEAR(core->step(Vec{-0.5})[0], 0.48268617312910006, 1e-6);
  // Linear: a = W o + b exactly, in double: W = [1 -2], b = 0.25.
  c = sized(PolicyType::kLinear, 2, 1);
  core = make_core(c);
  core->set_theta(Vec{1.0, -2.0, 0.25});
  EXPECT_EQ(core->step(Vec{0.5, 0.125})[0], 0.5);
}

TEST(PolicyTypes, LayoutsNameTheirBlocksInOrder) {
  auto names = [](const PolicyConfig& c) {
    std::vector<std::string> out;
    for (const optim::Block& b : policy_layout(c)) out.push_back(b.name);
    return out;
  };
  using S = std::vector<std::string>;
  EXPECT_EQ(names(config_of(PolicyType::kEsn, 1)), (S{"W_s", "W_h", "W_a"}));
  EXPECT_EQ(names(config_of(PolicyType::kEsn, 2)), (S{"W_s", "W_h", "W_s_1", "W_h_1", "W_a"}));
  EXPECT_EQ(names(config_of(PolicyType::kGru, 2)), (S{"W_x", "W_h", "W_x_1", "W_h_1", "W_a"}));
  EXPECT_EQ(names(config_of(PolicyType::kMlp, 2)), (S{"W_x", "W_x_1", "W_a"}));
  EXPECT_EQ(names(config_of(PolicyType::kLinear, 1)), (S{"W_a"}));
  const optim::BlockLayout lstm = policy_layout(config_of(PolicyType::kLstm, 2));
  EXPECT_EQ(lstm[0].rows, 20);  // 4 gates × 5 units
  EXPECT_EQ(lstm[0].cols, 4);   // 3 inputs + bias
  EXPECT_EQ(lstm[2].cols, 6);   // layer 2 takes the 5 units + bias
  EXPECT_EQ(lstm[4].cols, 6);   // W_a: 5 features + bias
  EXPECT_EQ(policy_step_macs(config_of(PolicyType::kLinear, 1)), 8);
}

TEST(PolicyTypes, InitialThetaIsKeyedByTheSeed) {
  for (const auto type : {PolicyType::kGru, PolicyType::kLstm, PolicyType::kMlp, PolicyType::kEsn}) {
    const PolicyConfig c = config_of(type, 2);
    const Eigen::VectorXd a = policy_initial_theta(c, 3), b = policy_initial_theta(c, 3),
                          other = policy_initial_theta(c, 4);
    EXPECT_EQ(a, b) << name_of(c);
    EXPECT_NE(a, other) << name_of(c);
    EXPECT_TRUE(a.allFinite());
  }
  // The paper's ESN keeps the θ_0 it always had.
  const PolicyConfig esn = config_of(PolicyType::kEsn, 1);
  EXPECT_EQ(policy_initial_theta(esn, 3), initial_theta(esn.esn, 3));
  // A deep ESN's first reservoir is the single ESN's.
  const Eigen::VectorXd deep = policy_initial_theta(config_of(PolicyType::kEsn, 2), 3), one = initial_theta(esn.esn, 3);
  const Eigen::Index reservoir = policy_layout(esn)[0].size() + policy_layout(esn)[1].size();
  EXPECT_EQ(deep.head(reservoir), one.head(reservoir));
  // GRU weights U(±1/√h), the readout's bias column zero; linear starts at zero (ARS).
  const PolicyConfig gru = config_of(PolicyType::kGru, 1);
  const Eigen::VectorXd g = policy_initial_theta(gru, 1);
  EXPECT_LE(g.head(policy_layout(gru)[0].size()).cwiseAbs().maxCoeff(), 1.0 / std::sqrt(5.0));
  EXPECT_EQ(g.tail(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(policy_initial_theta(config_of(PolicyType::kLinear, 1), 1).cwiseAbs().maxCoeff(), 0.0);
}

TEST(PolicyTypes, NoAllocationPerStepInTheRollout) {
  for (const auto type :
       {PolicyType::kGru, PolicyType::kLstm, PolicyType::kMlp, PolicyType::kLinear, PolicyType::kEsn}) {
    testing::FakeEnv env(env::ActionType::kContinuous, 300);
    const env::ObservationFilter filter(env, env::ObservationMode::kFull);
    const PolicyConfig c = policy_config_for(env, filter, HeadKind::kGaussian, config_of(type, 2));
    Policy policy(c, HeadKind::kGaussian);
    Eigen::VectorXd theta = policy_initial_theta(c, 2);
    theta.array() += 0.01;
    rng::Stream st(rng::Key{.run_seed = 1, .purpose = rng::Purpose::kAction});
    (void)run_episode(env, filter, policy, as_span(theta), 1, st);  // warm up
    const long before = spsarl::testing::allocation_count();
    const EpisodeResult r = run_episode(env, filter, policy, as_span(theta), 2, st);
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << name_of(c) << ", " << r.steps << " steps";
    EXPECT_GT(r.steps, 10);
  }
}

TEST(PolicyTypes, MemoryCoversTheFloatWeights) {
  for (const auto type : {PolicyType::kGru, PolicyType::kLstm, PolicyType::kMlp, PolicyType::kLinear, PolicyType::kEsn})
    for (const int layers : {1, 3}) {
      PolicyConfig c = config_of(type, layers);
      c.hidden_size = 512;
      const auto d = static_cast<std::size_t>(optim::layout_size(policy_layout(c)));
      const std::size_t bytes = policy_memory_bytes(c);
      EXPECT_GE(bytes, (type == PolicyType::kLinear ? 8 : 4) * d) << name_of(c);
      EXPECT_LE(bytes, 8 * d + 200000) << name_of(c);
    }
}

TEST(PolicyTypes, BadConfigsAreRefused) {
  PolicyConfig c = config_of(PolicyType::kGru, 1);
  c.hidden_size = 0;
  EXPECT_THROW((void)make_core(c), std::invalid_argument);
  c = config_of(PolicyType::kEsn, 2);
  c.deep[0].leaking_rate = 0.0;
  EXPECT_THROW((void)policy_layout(c), std::invalid_argument);
  const std::unique_ptr<Core> core = make_core(config_of(PolicyType::kLstm, 1));
  EXPECT_THROW(core->set_theta(Vec(3, 0.0)), std::invalid_argument);
  EXPECT_THROW((void)core->step(Vec(2, 0.0)), std::invalid_argument);
  EXPECT_EQ(parse_policy_type("lstm"), PolicyType::kLstm);
  EXPECT_THROW((void)parse_policy_type("transformer"), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::policy

namespace spsarl::policy {
namespace {

// Every head on every type, through the rollout: greedy and deterministic draw nothing (any action
// stream gives the same episode), softmax's mean mode is the greedy policy on the same θ, and the
// sampling heads' episodes depend on their stream.
TEST(PolicyTypes, EveryHeadActsOnEveryType) {
  struct Case {
    env::ActionType action;
    HeadKind head;
  };
  const Case cases[] = {{env::ActionType::kDiscrete, HeadKind::kGreedy},
                        {env::ActionType::kDiscrete, HeadKind::kSoftmax},
                        {env::ActionType::kContinuous, HeadKind::kGaussian},
                        {env::ActionType::kContinuous, HeadKind::kDeterministic}};
  for (const auto type : {PolicyType::kGru, PolicyType::kLstm, PolicyType::kMlp, PolicyType::kLinear, PolicyType::kEsn})
    for (const int layers : {1, 2})
      for (const Case& k : cases) {
        testing::FakeEnv env(k.action, 60);
        const env::ObservationFilter filter(env, env::ObservationMode::kFull);
        const PolicyConfig c = policy_config_for(env, filter, k.head, config_of(type, layers));
        const std::string what = name_of(c) + ", head " + std::string(to_string(k.head));
        Policy policy(c, k.head);
        Eigen::VectorXd theta = policy_initial_theta(c, 3);
        theta.array() += 0.3;  // linear starts at zero; move every type off its start
        auto episode = [&](std::uint64_t stream_seed, std::uint64_t env_seed, ActionMode mode, Policy& p) {
          rng::Stream st(rng::Key{.run_seed = stream_seed, .purpose = rng::Purpose::kAction});
          return run_episode(env, filter, p, as_span(theta), env_seed, st, RolloutOptions{.mode = mode});
        };
        int differ = 0;
        for (std::uint64_t e = 0; e < 6; ++e) {
          const EpisodeResult a = episode(1, e, ActionMode::kSample, policy), b = episode(2, e, ActionMode::kSample, policy);
          ASSERT_FALSE(std::isnan(a.total_reward)) << what;
          differ += a.total_reward != b.total_reward || a.steps != b.steps;
          if (k.head == HeadKind::kSoftmax) {
            Policy greedy(policy_config_for(env, filter, HeadKind::kGreedy, config_of(type, layers)), HeadKind::kGreedy);
            const EpisodeResult m = episode(1, e, ActionMode::kMean, policy), g = episode(2, e, ActionMode::kSample, greedy);
            EXPECT_EQ(m.total_reward, g.total_reward) << what << ", episode " << e;
            EXPECT_EQ(m.steps, g.steps) << what << ", episode " << e;
          }
        }
        const bool draws = k.head == HeadKind::kSoftmax || k.head == HeadKind::kGaussian;
        if (draws) {
          EXPECT_GT(differ, 0) << what << ": the sampled actions never changed an episode";
        } else {
          EXPECT_EQ(differ, 0) << what << ": the action stream changed an episode";
        }
      }
}

}  // namespace
}  // namespace spsarl::policy
