// libFuzzer: a world mesh file (OBJ or ASCII PLY; the first input byte picks which) through the
// loader worlds use. Besides ASan / UBSan, checks its contract: a loaded mesh has faces, every
// index is inside the vertex list, every vertex is finite and bounded, one surface per triangle;
// a refused file says why.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "peral/sim/triangle_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The loader picks the format by extension: the input as a file of this process.
  static const std::string base = "/tmp/peral_fuzz_mesh_" + std::to_string(::getpid());
  const std::string path = base + (data[0] & 1 ? ".ply" : ".obj");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) std::abort();
  std::fclose(f);
  peral::sim::TriangleMesh m;
  std::string why;
  const bool ok = peral::sim::load_mesh_file(path, m, &why);
  std::remove(path.c_str());
  if (!ok) {
    if (why.empty()) std::abort();
    return 0;
  }
  if (m.triangles.empty() || m.surfaces.size() != m.triangles.size()) std::abort();
  for (const auto& t : m.triangles)
    if (t.minCoeff() < 0 || static_cast<std::size_t>(t.maxCoeff()) >= m.vertices.size())
      std::abort();
  for (const auto& v : m.vertices)
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 1e5f) std::abort();
  return 0;
}
