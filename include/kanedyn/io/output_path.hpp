// The files a run writes (--csv, --plot, --html, --output), checked before the run: a run of
// minutes whose page then fails on a missing folder, an empty path that writes nothing and says
// nothing, or two outputs where the second overwrites the first, all waste the user's run.
#pragma once

#include <string>
#include <vector>

namespace kanedyn::io {

enum class OutputKind {
  file,            // any file name
  file_or_stdout,  // a file name, or "-" for the standard output
  plot,            // a file name ending in .svg or .png (check_plot_path)
};

struct OutputPath {
  std::string option;  // as the user wrote it: "--csv"
  std::string path;
  OutputKind kind = OutputKind::file;
};

// Throws kanedyn::Error "OPTION: ..." for the first output that cannot be written: an empty path,
// a directory, a folder that does not exist or is not writable, a file that is not writable, a
// plot's extension; and for two outputs naming one file.
void check_output_paths(const std::vector<OutputPath>& outputs);

}  // namespace kanedyn::io
