// libFuzzer: a world file (YAML: floor, walls, boxes, cylinders, ramps, dummy, meshes) through
// World::parse, what `peral run` and `peral check` load for the simulator. Mesh paths resolve in
// the repository's config/worlds, so shipped meshes can be named. Contract: a parsed world or a
// WorldError; its triangles index its vertices, every vertex is finite, every triangle has a
// surface and belongs to a primitive.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "peral/sim/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto w = peral::sim::World::parse(text, "fuzz.yaml", PERAL_WORLDS_DIR);
    const auto& m = w.mesh;
    if (m.surfaces.size() != m.triangles.size()) std::abort();
    for (const auto& t : m.triangles)
      if (t.minCoeff() < 0 || static_cast<std::size_t>(t.maxCoeff()) >= m.vertices.size())
        std::abort();
    for (const auto& v : m.vertices)
      if (!v.allFinite()) std::abort();
    for (const auto& s : m.surfaces)
      if (s.primitive != peral::sim::kNoPrimitive && !w.primitive(s.primitive)) std::abort();
  } catch (const peral::sim::WorldError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
