// Fuzz target: a CSV file through source.csv_measurements (the plugin class, as the host
// creates it). The first input byte picks one of a few parameter sets (layouts, columns).
#include <map>

#include "csv_measurements_source.hpp"
#include "estgraph/error.hpp"
#include "estgraph/parameters.hpp"
#include "fuzz_support.hpp"

using estgraph::Value;

namespace {
Value names(std::initializer_list<const char*> list) {
  Value::List items;
  for (const char* s : list) items.push_back(Value::string(s));
  return Value::list(items);
}

estgraph::Parameters parameters(unsigned choice, const std::string& path) {
  const estgraph::PluginManifest manifest = estgraph::plugins::CsvMeasurementsSource::manifest();
  std::map<std::string, Value> given{{"path", Value::string(path)}};
  switch (choice % 4) {
    case 0: break;  // wide, every column a measurement
    case 1:
      given["truth_columns"] = names({"x", "v"});
      given["measurement_columns"] = names({"range", "bearing"});
      break;
    case 2:
      given["layout"] = Value::string("long");
      given["auxiliary_columns"] = names({"px", "py"});
      break;
    case 3:
      given["initial_time"] = Value::real(0.0);
      given["delimiter"] = Value::string(";");
      break;
  }
  std::map<std::string, Value> values;
  for (const auto& spec : manifest.parameters.specs()) {
    const auto it = given.find(spec.name);
    values[spec.name] = it != given.end() ? it->second : spec.default_value ? *spec.default_value : Value();
  }
  return estgraph::Parameters("csv", values);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto path = estgraph_fuzz::input_file("input.csv", estgraph_fuzz::text_of(data + 1, size - 1));
  try {
    const estgraph::plugins::CsvMeasurementsSource source(parameters(data[0], path.string()));
    (void)source.read();
  } catch (const estgraph::Error&) {
  }
  return 0;
}
