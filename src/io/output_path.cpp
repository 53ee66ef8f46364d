#include "kanedyn/io/output_path.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/io/plot.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace kanedyn::io {

namespace fs = std::filesystem;

namespace {
void check_one(const OutputPath& o) {
  const std::string& p = o.path;
  const std::string quoted = "'" + printable(p) + "'";
  if (p.empty()) throw Error(o.option + ": the path is empty, expected a file name");
  if (o.kind == OutputKind::file_or_stdout && p == "-") return;
  if (o.kind == OutputKind::plot) {
    try {
      check_plot_path(p);
    } catch (const Error& e) {
      throw Error(o.option + ": " + e.message());
    }
  }
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw Error(o.option + ": " + quoted + " is a directory, expected a file name");
  const fs::path parent = fs::path(p).parent_path();
  const fs::path folder = parent.empty() ? fs::path(".") : parent;
  if (!fs::is_directory(folder, ec))
    throw Error(o.option + ": cannot write " + quoted + ": the folder '" + printable(folder.string()) +
                (fs::exists(folder, ec) ? "' is not a directory" : "' does not exist"));
  // access() answers for the real user, which is the user running kanedyn; a file that exists
  // must itself be writable (a device such as /dev/full is, and fails only when written).
  if (fs::exists(p, ec)) {
    if (::access(p.c_str(), W_OK) != 0) throw Error(o.option + ": cannot write " + quoted + ": permission denied");
  } else if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw Error(o.option + ": cannot write " + quoted + ": the folder '" + printable(folder.string()) +
                "' is not writable");
  }
}

// One name per file: the absolute path with `.` and `..` resolved and symlinks followed where
// they exist, so that `a.csv` and `./a.csv` are one file.
fs::path identity(const std::string& p) {
  std::error_code ec;
  fs::path id = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) id = fs::absolute(p).lexically_normal();
  return id;
}
}  // namespace

void check_output_paths(const std::vector<OutputPath>& outputs) {
  for (const OutputPath& o : outputs) check_one(o);
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const OutputPath& a = outputs[j];
      const OutputPath& b = outputs[i];
      if (a.path == "-" || b.path == "-" || identity(a.path) != identity(b.path)) continue;
      throw Error(b.option + ": '" + printable(b.path) + "' is also the " + a.option +
                  " file, and one would overwrite the other; give each output its own file");
    }
}

}  // namespace kanedyn::io
