#pragma once
// PCD v0.7 point files (the Point Cloud Library's format): PERAL's one reader and one writer.
//
// Reads DATA ascii, binary and binary_compressed (LZF; fields stored column by column), numeric
// x/y/z fields of any PCD type (I/U 1..8 bytes, F 4/8); every other field with COUNT 1 is read
// by name into `extra` (e.g. a survey reference's `label` and `height`), fields with COUNT > 1
// are skipped over. Writes x y z plus any number of named float32 fields.
// Total on hostile input: every header value is parsed strictly and every size is checked in
// overflow-safe arithmetic against the bytes actually present before anything is allocated, so a
// header claiming 10^14 points, `abc` where a number belongs, a lying compressed size or a
// truncated body is an error naming the file, the line and the value; memory stays bounded by a
// small multiple of the file size. Nothing throws. Written for PERAL (PCL's pcl::io aborts on
// such headers).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace peral::util {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

struct PcdReadOptions {
  std::size_t max_points{
      0};  ///< 0: every point; else keep every k-th so at most this many are read
};

struct PcdCloud {
  bool ok{false};
  std::string error;  ///< "<file>:<line>: what is wrong" (line of the header key or data row)
  std::vector<Eigen::Vector3f> points;  ///< finite x y z, in file order
  std::size_t non_finite{0};            ///< points skipped because x, y or z is NaN / inf
  std::size_t declared{0};              ///< POINTS of the header
  PcdEncoding encoding{PcdEncoding::Binary};
  /// Every other field with COUNT 1, by name: one value per entry of `points` (as float).
  std::map<std::string, std::vector<float>> extra;
};

/// A float32 field written after x y z, one value per point (e.g. `label`, `height`).
struct PcdField {
  std::string name;
  std::vector<float> values;
};

struct PcdWriteOptions {
  PcdEncoding encoding{PcdEncoding::Binary};
  std::vector<PcdField> extra;  ///< in this order after x y z
  std::string comment;          ///< a second `#` header line saying what the fields mean (one line)
};

/// Read a PCD file. Never throws; !ok with `error` on any problem.
PcdCloud read_pcd(const std::string& path, const PcdReadOptions& opt = {});
/// Same from bytes in memory; `name` stands for the file in messages.
PcdCloud parse_pcd(const std::uint8_t* data, std::size_t n, const std::string& name,
                   const PcdReadOptions& opt = {});

/// "" when `opt` can describe `pts` (every extra field named by one token that is not x, y, z
/// or another field's name, with one value per point; comment on one line), else what is wrong.
std::string check_pcd_write(const std::vector<Eigen::Vector3f>& pts, const PcdWriteOptions& opt);
/// PCD bytes with FIELDS x y z (float32) and `opt.extra`, in `opt.encoding`. `opt` must pass
/// check_pcd_write (write_pcd checks it).
std::string encode_pcd(const std::vector<Eigen::Vector3f>& pts, const PcdWriteOptions& opt);
std::string encode_pcd(const std::vector<Eigen::Vector3f>& pts,
                       PcdEncoding enc = PcdEncoding::Binary);
/// Write `encode_pcd` atomically (temp file + rename). False with `why` on bad options or I/O
/// errors.
bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts,
               const PcdWriteOptions& opt, std::string* why = nullptr);
bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts,
               std::string* why = nullptr, PcdEncoding enc = PcdEncoding::Binary);

}  // namespace peral::util
