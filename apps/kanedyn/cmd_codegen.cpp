#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/codegen.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct CodegenOptions {
  std::string model, output, name;
  std::vector<std::string> sets;
};

// The file's stem with every character that cannot be in an identifier replaced by _.
std::string default_name(const std::string& path) {
  std::string n = std::filesystem::path(path).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  if (n.empty() || std::isdigit(static_cast<unsigned char>(n[0]))) n = "model_" + n;
  return n;
}

void run_codegen(const CodegenOptions& o) {
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets));
  const std::string code =
      io::generate_impulse_header(compiled, {o.name.empty() ? default_name(o.model) : o.name, o.model});
  if (o.output.empty()) {
    std::cout << code;
    return;
  }
  std::ofstream out(o.output);
  out << code;
  out.close();
  if (!out) throw Error("--output " + o.output + ": cannot write the file (does its directory exist?)");
}
}  // namespace

void add_codegen_command(CLI::App& app) {
  auto o = std::make_shared<CodegenOptions>();
  CLI::App* cmd = app.add_subcommand(
      "codegen", "Write the model's impulse solve as a C++ header with its sizes fixed (docs/codegen.md)");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("-o,--output", o->output, "write the header to FILE (default: the standard output)");
  cmd->add_option("--name", o->name, "namespace of the generated code (default: the model file's name)");
  cmd->add_option("--set", o->sets, "override a parameter's default or a restitution: NAME=VALUE (repeatable)");
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--output"}});
    run_codegen(*o);
  });
}

}  // namespace kanedyn::app
