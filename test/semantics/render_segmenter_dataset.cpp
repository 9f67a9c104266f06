// Renders the simulated RGB + ground-truth class images that scripts/train_segmenter trains on and
// that test_shipped_segmenter evaluates: RgbdModel (640x480, headlight) at random ground-robot
// camera poses (0.45 m above a floor with headroom, random yaw, 0-25° pitch down) in the given
// worlds. Frame i uses seed first_seed + i for its pose, world and noise: deterministic.
// Output (for numpy): <out>.rgb.u8 (N x H x W x 3), <out>.labels.u8 (N x H x W, 255 = no class or
// no depth), <out>.txt ("N H W"), at --width x --height (area-downscaled like OnnxSegmenter).
#include "segmenter_dataset.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::string> worlds;
  std::string out;
  std::uint64_t first_seed = 1;
  int count = 0, width = 160, height = 120;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--world")
      worlds.push_back(v);
    else if (k == "--out")
      out = v;
    else if (k == "--first-seed")
      first_seed = std::stoull(v);
    else if (k == "--count")
      count = std::stoi(v);
    else if (k == "--width")
      width = std::stoi(v);
    else if (k == "--height")
      height = std::stoi(v);
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  if (worlds.empty() || out.empty() || count <= 0) {
    std::cerr << "usage: semantic_render_dataset --world w.yaml [--world ...] --first-seed S "
                 "--count N [--width 160 --height 120] --out prefix\n";
    return 2;
  }
  try {
    me::SegmenterDataset data(worlds);
    std::ofstream rgb(out + ".rgb.u8", std::ios::binary),
        labels(out + ".labels.u8", std::ios::binary);
    for (int i = 0; i < count; ++i) {
      const me::SegmenterSample s = data.render(first_seed + i, width, height);
      rgb.write(reinterpret_cast<const char*>(s.rgb.data), std::streamsize(s.rgb.total() * 3));
      labels.write(reinterpret_cast<const char*>(s.labels.data), std::streamsize(s.labels.total()));
      if ((i + 1) % 100 == 0) std::fprintf(stderr, "%d/%d frames\n", i + 1, count);
    }
    std::ofstream(out + ".txt") << count << " " << height << " " << width << "\n";
  } catch (const std::exception& e) {
    std::cerr << "semantic_render_dataset: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
