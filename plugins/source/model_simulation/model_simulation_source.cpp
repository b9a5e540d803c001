#include "model_simulation_source.hpp"

#include "estgraph/error.hpp"
#include "estgraph/random.hpp"

namespace estgraph::plugins {

PluginManifest ModelSimulationSource::manifest() {
  PluginManifest m;
  m.name = "source.model_simulation";
  m.kind = PluginKind::Source;
  m.version = "1.0.0";
  m.description = "Draws states and measurements from the generative model on its input edge";
  m.parameters
      .integer("epochs", 100, "", "Number T of measurement epochs (epoch 0 is the prior)", 0.0)
      .real("time_step", 1.0, "s", "Time between epochs", 0.0)
      .real("initial_time", 0.0, "s",
            "Time t_0 of epoch 0; added to every time stamp the model draws (models see epoch "
            "indices, so this only labels the data)")
      .integer("seed_offset", 0, "",
               "Mixed into the run's seed (Random::derive), to draw a different data set from "
               "the same graph seed",
               0.0);
  return m;
}

ModelSimulationSource::ModelSimulationSource(const Parameters& params)
    : node_(params.node()),
      epochs_(static_cast<int>(params.integer("epochs"))),
      time_step_(params.real("time_step")),
      initial_time_(params.real("initial_time")),
      seed_offset_(static_cast<std::uint64_t>(params.integer("seed_offset"))) {
  if (epochs_ < 0) params.fail("epochs", "must be >= 0");
  if (!(time_step_ > 0.0)) params.fail("time_step", "must be > 0");
}

void ModelSimulationSource::set_input_model(std::shared_ptr<const Model> model) {
  if (!model)
    throw ConfigError(node_label("source.model_simulation", node_) + ": the input model is null");
  if (model->generative() == nullptr)
    throw CapabilityError("source.model_simulation (node '" + node_ +
                          "'): the model on its input edge cannot simulate (it does not provide "
                          "GenerativeModel)");
  model_ = std::move(model);
}

DataSetPtr ModelSimulationSource::generate(const RunContext& context) {
  if (!model_)
    throw ConfigError("source.model_simulation (node '" + node_ +
                      "') needs a generative model on an input edge: add `<model> -> " + node_ +
                      "` to the graph's edges");
  Random random(seed_offset_ == 0 ? context.seed : Random::derive(context.seed, seed_offset_));
  DataSetPtr drawn = model_->generative()->simulate(epochs_, time_step_, random);
  if (initial_time_ == 0.0) return drawn;
  auto shifted = std::make_shared<DataSet>(*drawn);
  shifted->initial_time += initial_time_;
  for (MeasurementEpoch& epoch : shifted->epochs) epoch.time += initial_time_;
  return shifted;
}

}  // namespace estgraph::plugins
