// A run config's ESN task: environment, filter, ESN sizes, θ_0, and the SPSA options.
#include "spsarl/train/esn_setup.hpp"

#include "spsarl/env/registry.hpp"
#include "spsarl/train/memory_estimate.hpp"

namespace spsarl::train {

policy::EsnConfig esn_config(const config::Config& c, const env::Env& env) {
  const env::ObservationFilter filter(env, c.env.observation);
  const policy::HeadKind head = c.policy.head;
  return policy::EsnConfig{
      .n_inputs = filter.output_dim(),
      .n_outputs = policy::head_outputs(head, env),
      .reservoir_size = c.policy.reservoir_size,
      .input_connectivity = c.policy.input_connectivity,
      .reservoir_connectivity = c.policy.reservoir_connectivity,
      .spectral_radius = c.policy.spectral_radius,
      .leaking_rate = c.policy.leaking_rate,
      .output_scaling = c.policy.output_scaling,
      // θ± keep W_h's sparsity pattern only with keep_sparsity or when W_h is never perturbed;
      // otherwise the sparse kernel could not serve a single perturbed episode.
      .kernel = c.spsa.keep_sparsity || c.spsa.variant == optim::Variant::kOutput ? policy::EsnKernel::kAuto
                                                                                : policy::EsnKernel::kDense,
  };
}

optim::SpsaOptions spsa_options(const config::Config& c) {
  optim::SpsaOptions o;
  o.gains = optim::SpsaGains{.l = c.spsa.learning_rate(), .c = c.spsa.c, .L = c.spsa.L,
                             .alpha = c.spsa.alpha, .gamma = c.spsa.gamma};
  o.variant = c.spsa.variant;
  o.directions = c.spsa.directions;
  o.keep_sparsity = c.spsa.keep_sparsity;
  o.schedule = c.spsa.schedule;
  o.seed = c.run.seed;
  o.plateau = optim::PlateauEscapeOptions{.patience = c.spsa.plateau_patience,
                                          .growth = c.spsa.plateau_growth,
                                          .max_scale = c.spsa.plateau_max_scale};
  return o;
}

EsnSetup make_esn_setup(const config::Config& c) {
  check_memory_fits(c, available_memory_bytes(), ranks_on_this_host());  // refuse before θ_0 is built
  EsnSetup s;
  s.env = env::make(c.env.id, c.env.options());
  s.filter = std::make_unique<env::ObservationFilter>(*s.env, c.env.observation);
  s.esn = esn_config(c, *s.env);
  s.head = c.policy.head;
  s.layout = policy::esn_layout(s.esn);
  s.theta_initial = policy::initial_theta(s.esn, c.run.seed);
  return s;
}

}  // namespace spsarl::train
