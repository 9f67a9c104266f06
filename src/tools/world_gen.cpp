// world_gen: writes a procedurally generated world (docs/worlds.md, "Generated worlds") and its
// ground truth. No roscore needed.
#include "marsupial_explorer/sim/world_generator.h"

#include <boost/program_options.hpp>

#include <fstream>
#include <iostream>
#include <limits>

namespace po = boost::program_options;

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!(out << text)) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "world_gen --seed N --out w.yaml [--family F] [--info info.yaml]\n"
      "world_gen --analyze w.yaml [--info info.yaml]\n"
      "Writes a generated world (docs/worlds.md, \"Generated worlds\") whose ground truth\n"
      "(the Husky's reachability from the start) agrees with its family, and prints that\n"
      "ground truth. Seeds 1000-1999 are for tuning; 2000 and up are held back for evaluation");
  long long seed = -1;
  std::string out, family_name = "mixed", info_path, analyze;
  bool verbose = false;
  opts.add_options()("help,h", "print this help")("seed", po::value(&seed),
                                                  "world seed, 0 .. 4294967295 (required)")(
      "out", po::value(&out), "world YAML file to write (required)")(
      "family", po::value(&family_name)->default_value("mixed"),
      ("one of: " + joined(me::familyNames())).c_str())(
      "info", po::value(&info_path), "also write the ground-truth summary (YAML) to this file")(
      "verbose,v", po::bool_switch(&verbose), "say why each rejected layout was rejected")(
      "analyze", po::value(&analyze), "print the ground truth of an existing world file instead");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "world_gen: " << e.what() << "\n(see world_gen --help)\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (!analyze.empty()) {
    if (vm.count("seed") || !out.empty()) {
      std::cerr << "world_gen: --analyze takes no --seed or --out\n(see world_gen --help)\n";
      return 2;
    }
    try {
      const std::string info =
          me::toYaml(me::WorldGenerator().analyze(me::World::fromYamlFile(analyze)));
      if (!info_path.empty()) writeFile(info_path, info);
      std::cout << info;
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "world_gen: error: " << e.what() << "\n";
      return 1;
    }
  }
  const auto family = me::familyFromName(family_name);
  std::string bad;
  if (!vm.count("seed"))
    bad = "--seed is required";
  else if (seed < 0 || seed > std::numeric_limits<std::uint32_t>::max())
    bad = "--seed must be in 0 .. 4294967295, not " + std::to_string(seed);
  else if (out.empty())
    bad = "--out is required";
  else if (!family)
    bad = "--family '" + family_name + "' is not one of: " + joined(me::familyNames());
  if (!bad.empty()) {
    std::cerr << "world_gen: " << bad << "\n(see world_gen --help)\n";
    return 2;
  }
  std::vector<std::string> rejected;
  try {
    const me::WorldGenerator generator;
    const me::WorldGenerator::Result r = generator.generate(static_cast<std::uint32_t>(seed),
                                                            *family, verbose ? &rejected : nullptr);
    for (const std::string& why : rejected) std::cerr << "world_gen: rejected " << why << "\n";
    writeFile(out, r.yaml);
    const std::string info = me::toYaml(r.info);
    if (!info_path.empty()) writeFile(info_path, info);
    std::cout << "world_gen: wrote " << out << "\n" << info;
    return 0;
  } catch (const std::exception& e) {
    for (const std::string& why : rejected) std::cerr << "world_gen: rejected " << why << "\n";
    std::cerr << "world_gen: error: " << e.what() << "\n";
    return 1;
  }
}
