// topopose models: list the built-in model trees, show one, or derive a
// model tree from a BVH skeleton (FORMATS.md section 5).
#include "command.h"

#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/io/model_io.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace {

struct Options {
  std::string show, bvh, name, out;
  std::vector<std::string> drop;
};

std::function<int()> setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--show", o->show, "a built-in name or a model file: validate and print it");
  sub.add_option("--from-bvh", o->bvh, "derive a model tree from this BVH file")
      ->check(CLI::ExistingFile);
  sub.add_option("--drop", o->drop,
                 "with --from-bvh: remove the ends whose name contains one of these words, with\n"
                 "their branch (e.g. --drop Eye,Toe: parts a skeleton of the hull never shows)")
      ->delimiter(',');
  sub.add_option("--name", o->name, "name of the derived model (default: the BVH file's stem)");
  sub.add_option("--out", o->out, "write the derived or shown model here instead of stdout");
  sub.footer(
      "Examples:\n"
      "  topopose models\n"
      "  topopose models --show hand\n"
      "  topopose models --from-bvh dancer.bvh --drop Eye --out dancer_model.json\n"
      "  topopose match --model dancer_model.json --tree tree.json --out result.json");
  return std::function<int()>([o] {
    const auto dirs = topopose::io::modelSearchDirs(TOPOPOSE_DATA_DIR);
    if (!o->bvh.empty() && !o->show.empty())
      throw topopose::InputError("--from-bvh and --show: give one of them");
    auto emit = [&](const topopose::ModelTree& m) {
      if (o->out.empty())
        std::cout << topopose::io::modelToJson(m).dump(2) << "\n";
      else {
        topopose::io::writeModel(m, o->out);
        std::cout << "model \"" << m.name << "\" (" << m.parts.size() << " parts, "
                  << m.edges.size() << " edges): " << o->out << "\n";
      }
      return 0;
    };
    if (!o->bvh.empty()) {
      const std::string name =
          o->name.empty() ? std::filesystem::path(o->bvh).stem().string() : o->name;
      return emit(topopose::io::modelFromBvh(topopose::io::readBvh(o->bvh), name, o->drop));
    }
    if (!o->show.empty()) return emit(topopose::io::readModel(o->show, dirs));
    for (const std::string& n : topopose::io::builtinModelNames()) {
      std::string path;
      try {
        path = topopose::io::resolveModelPath(n, dirs);
      } catch (const topopose::InputError& e) {
        std::cout << n << ": not found (" << e.what() << ")\n";
        continue;
      }
      const topopose::ModelTree m = topopose::io::readModelFile(path);
      std::cout << m.name << " (" << (m.complete ? "complete" : "incomplete")
                << (m.chirality != topopose::Chirality::None
                        ? std::string(", ") + topopose::toString(m.chirality) + " hand"
                        : std::string())
                << "): ";
      for (std::size_t i = 0; i < m.parts.size(); ++i) std::cout << (i ? ", " : "") << m.parts[i];
      std::cout << "\n  " << path << "\n";
    }
    return 0;
  });
}

}  // namespace

TOPOPOSE_COMMAND("models", "list the built-in model trees, or derive one from a BVH skeleton",
                 setup);
