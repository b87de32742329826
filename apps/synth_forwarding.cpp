// `sherd synth ...` hands its arguments to the sherd-synth executable that is
// built and installed beside sherd (see apps/synth/main.cpp for why it is a
// separate program).
#include "commands.h"

#include "sherd/errors.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace sherd::cli {

void add_synth_forwarding(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "synth", "Writes labelled synthetic fragments (gt_facet, gt_fracture per vertex) and a manifest.\n"
               "See sherd synth --help.");
  sub->prefix_command();  // every argument, --help included, goes to sherd-synth
  sub->set_help_flag();
  sub->callback([sub] {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path program = (ec ? std::filesystem::path(".") : self.parent_path()) / "sherd-synth";
    std::vector<std::string> args{program.string(), "synth"};
    for (const std::string& arg : sub->remaining()) args.push_back(arg);
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    throw IoError(program, std::string("cannot run the generator: ") + std::strerror(errno));
  });
}

}  // namespace sherd::cli
