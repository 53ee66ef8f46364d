#include "kanedyn/io/load.hpp"

#include "kanedyn/io/model_loader.hpp"

namespace kanedyn {

CompiledModel load(const std::string& path, const Overrides& overrides, const CompileOptions& options) {
  return compile_model(io::load_model(path, overrides), options);
}

CompiledModel loads(const std::string& yaml, const std::string& name, const Overrides& overrides,
                    const CompileOptions& options) {
  return compile_model(io::load_model_from_string(yaml, name, overrides), options);
}

DesignStudy design_study(const std::string& path, const Overrides& overrides) {
  return DesignStudy(load(path, overrides, {.tangents = true}));
}

}  // namespace kanedyn
