#include "peral/mapping/map_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "peral/mapping/atomic_file.hpp"
#include "peral/mapping/octree_binary.hpp"
#include "peral/util/octree_bytes.hpp"

namespace peral::mapping {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

MapFileKind classify_map_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return MapFileKind::Missing;
  if (std::filesystem::file_size(path, ec) == 0) return MapFileKind::Empty;
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  if (first.rfind("# Octomap OcTree", 0) == 0) return MapFileKind::Octree;
  const std::string lf = lower(first);
  if (lf.rfind("# .pcd", 0) == 0 || lf.rfind("version", 0) == 0 || lf.rfind("fields", 0) == 0)
    return MapFileKind::Pcd;
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".pcd" && lf.rfind("#", 0) == 0) return MapFileKind::Pcd;  // leading comment lines
  return MapFileKind::Unknown;
}

std::unique_ptr<octomap::OcTree> read_octree(const std::string& path, std::string* why) {
  auto fail = [&](const std::string& m) -> std::unique_ptr<octomap::OcTree> {
    if (why) *why = "octree '" + path + "': " + m;
    return nullptr;
  };
  std::ifstream file(path, std::ios::binary);
  if (!file) return fail("cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // OctoMap's readers trust their input (a garbage body crashes them): check the structure first.
  const auto check =
      util::check_octree_file(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  if (!check.ok) return fail(check.why);
  std::istringstream in(bytes);
  if (bytes.rfind("# Octomap OcTree binary file", 0) == 0) {
    auto t = std::make_unique<octomap::OcTree>(0.1);
    if (!t->readBinary(in)) return fail("corrupt or truncated binary octree");
    return t;
  }
  std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(in));
  auto* t = dynamic_cast<octomap::OcTree*>(a.get());
  if (!t) return fail("not an OcTree (.ot of another tree type, or corrupt)");
  a.release();
  return std::unique_ptr<octomap::OcTree>(t);
}

bool write_octree(const octomap::OcTree& tree, const std::string& path, std::string* why) {
  // OcTree::writeBinaryConst's header and data, the data in one write instead of two ostream
  // byte writes per inner node (same bytes: MapFiles.OctreeFileHasWriteBinaryConstsBytes).
  return write_atomically(
      path,
      [&](std::ostream& out) {
        out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave "
               "the first line as it is!)\n#\n";
        out << "id " << tree.getTreeType() << std::endl;
        out << "size " << tree.size() << std::endl;
        out << "res " << tree.getResolution() << std::endl;
        out << "data" << std::endl;
        std::vector<std::uint8_t> data;
        append_octree_binary_data(tree, data);
        out.write(reinterpret_cast<const char*>(data.data()),
                  static_cast<std::streamsize>(data.size()));
        return static_cast<bool>(out);
      },
      why);
}

VoxelSetLoad load_voxel_set(const std::string& path, double resolution) {
  VoxelSetLoad r;
  auto fail = [&](const std::string& m) {
    r.ok = false;
    r.error = m;
    return r;
  };
  switch (classify_map_file(path)) {
    case MapFileKind::Missing:
      return fail("map file '" + path + "' does not exist (or is not a regular file)");
    case MapFileKind::Empty:
      return fail("map file '" + path + "' is empty");
    case MapFileKind::Unknown:
      return fail("map file '" + path +
                  "' is not a map: expected an OctoMap .bt/.ot or a PCD file");
    case MapFileKind::Octree: {
      std::string why;
      auto tree = read_octree(path, &why);
      if (!tree) return fail(why);
      r.native_resolution = tree->getResolution();
      const double res = resolution > 0 ? resolution : r.native_resolution;
      if (!VoxelSet::from_octree(*tree, res, r.voxels, &why))
        return fail("map file '" + path + "': " + why);
      break;
    }
    case MapFileKind::Pcd: {
      if (resolution <= 0)
        return fail("map file '" + path + "' is a point cloud: give an evaluation resolution");
      auto pcd = read_pcd(path);
      if (!pcd.ok) return fail(pcd.error);
      if (pcd.points.empty()) return fail("map file '" + path + "' contains no (finite) points");
      r.points = pcd.points.size();
      r.non_finite = pcd.non_finite;
      r.voxels = VoxelSet::from_points(pcd.points, resolution);
      break;
    }
  }
  if (r.voxels.empty()) return fail("map file '" + path + "' has no occupied voxels");
  r.ok = true;
  return r;
}

}  // namespace peral::mapping
