#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "cli/commands.hpp"
#include "io/atomic_write.hpp"
#include "io/io_error.hpp"
#include "io/run_file.hpp"
#include "io/xyz.hpp"

namespace granflow::cli {

namespace {

struct ExportOptions {
  std::filesystem::path run_file, output;
  std::int64_t frame = -1;
  bool overwrite = false;
};

int export_frame(const ExportOptions& o) {
  io::refuse_clashes({{o.output, "-o"}}, {{o.run_file, "the run file"}});
  if (std::filesystem::exists(o.output) && !o.overwrite)
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.output.string()));
  io::RunFileReader reader(o.run_file);
  const io::RunHeader header = reader.header();
  const io::Frame frame = reader.frame(o.frame);
  io::write_atomically(o.output, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    if (!out) throw io::IoError(fmt::format("cannot create '{}'", o.output.string()));
    write_xyz(out, header, frame);
    out.close();
    if (!out) throw io::IoError(fmt::format("cannot write '{}'", o.output.string()));
  });
  const std::int64_t index = o.frame < 0 ? reader.frame_count() + o.frame : o.frame;
  fmt::print("wrote frame {} (step {}, strain {:.6g}) of '{}' to '{}'\n", index, frame.step, frame.strain,
             o.run_file.string(), o.output.string());
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Export a frame of a run file to extended XYZ (OVITO)");
  cmd->add_option("run_file", opt->run_file, "granflow run file (.h5)")->required();
  cmd->add_option("--frame", opt->frame, "frame index; negative counts from the end (-1 = last)")
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "extended XYZ file to write")->required();
  cmd->add_flag("--overwrite", opt->overwrite, "replace an existing output file");
  cmd->callback([&action, opt] { action = [opt] { return export_frame(*opt); }; });
}

}  // namespace granflow::cli
