#pragma once
// OctoMap occupancy map fed by world-frame clouds. The fast path de-duplicates endpoints into
// voxel keys, carves free space along a budget of rays per frame (carve_rays, an evenly spaced
// subset whose phase rotates every frame, so successive frames carve different rays) bounded by
// carve_range and stopped short of the surface, de-duplicates the free keys, and updates each
// distinct voxel once, lazily (inner nodes refreshed by finish()). `plain` mode calls
// OcTree::insertPointCloud (every ray, every voxel) for comparison.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "peral/mapping/last_hit_index.hpp"
#include "peral/mapping/occupied_index.hpp"
#include "peral/mapping/see_through_bound.hpp"
#include "peral/mapping/voxel_change.hpp"

namespace peral::mapping {

struct MapperConfig {
  double resolution{0.05};  ///< [m] leaf size
  double max_range{12.0};   ///< [m] farther returns are not occupied; their rays are carved to here
  double min_range{0.15};   ///< [m] closer returns (robot shell) are dropped
  int carve_rays{200};      ///< free-space rays per frame (0 = one per point)
  double carve_range{4.0};  ///< [m] free space is carved this far at most (<= max_range)
  double carve_end_margin{
      0.1};          ///< [m] stop carving this short of the endpoint (keeps grazing floors)
  bool carve{true};  ///< free-space carving on/off
  /// Seen-through clearing on every ray (see_through_walker.hpp): an occupied voxel a ray
  /// crosses with free space between it and the ray's surface is set to one miss (free).
  bool see_through{false};
  /// [s] see_through clears only voxels not hit for at least this long (stale), by the insert()
  /// stamps. A moving object's voxels stop being hit when it leaves, so they go stale this long
  /// after and the next ray that sees through them clears them; voxels of surfaces that keep
  /// being hit are not cleared (less churn of grazing and edge voxels: ~40 % fewer cleared on
  /// the static tactical drive). Why 1 s: a voxel at 6 m gets ~2 returns per second, so 1 s
  /// leaves ~2 s (~4 looks) of the 3 s the issue allows. Costs ~1 ms per frame more than the
  /// full rule (mapping README). < 0: every occupied voxel (the full rule, no bookkeeping).
  /// Memory: the hits of the last see_through_after (8 B each, ~1.6 MB per second at 20k points
  /// and 10 Hz) plus 2 KB per 8^3 block ever hit.
  double see_through_after{1.0};
  double see_through_range{12.0};  ///< [m] rays are walked this far at most (<= max_range)
  /// Start each walk where a per-direction lower bound says the map can first be hit
  /// (see_through_bound.hpp) and skip the rays that cannot see anything through: the same
  /// result as walking every ray from the sensor (tested), several times cheaper. Off: reference.
  bool see_through_bound{true};
  double prob_hit{0.7};
  double prob_miss{0.4};
  double clamp_min{0.12};
  double clamp_max{0.97};
  bool plain{false};  ///< use OcTree::insertPointCloud (reference implementation, slow)
  std::size_t change_log_capacity{1u << 20};  ///< occupancy flips kept for changes_since() readers
};

struct InsertResult {
  bool inserted{false};
  std::size_t points{0};        ///< points in the frame
  std::size_t non_finite{0};    ///< NaN / inf points skipped
  std::size_t too_close{0};     ///< < min_range
  std::size_t out_of_range{0};  ///< > max_range (carved only)
  std::size_t occupied_updates{0};
  std::size_t free_updates{0};
  std::size_t rays{0};
  std::size_t clamped_skips{0};       ///< voxel updates skipped: leaf already clamped that way
  std::size_t seen_through{0};        ///< occupied voxels cleared by the seen-through walk
  std::size_t see_through_steps{0};   ///< single-voxel steps of that walk (its cost)
  std::size_t see_through_blocks{0};  ///< 8^3-voxel blocks it entered
  std::size_t see_through_stale{0};   ///< voxels stale after this frame (clearing candidates)
  bool see_through_rebuild{false};    ///< the walk's bound was rebuilt in this frame
};

/// Voxels at the map resolution (a pruned leaf of size 2^k counts 8^k).
struct VoxelCounts {
  std::size_t occupied{0};
  std::size_t free{0};
};

class OccupancyMapper {
 public:
  explicit OccupancyMapper(const MapperConfig& cfg = {});

  /// Insert one frame of world-frame points seen from `origin` (LiDAR position). Never throws.
  /// `stamp` [s]: the frame's time (see_through_after ages voxels by it); NaN: frames() * 0.1 s.
  InsertResult insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin,
                      double stamp = std::numeric_limits<double>::quiet_NaN());
  /// Refresh inner nodes and prune (call before serializing or iterating inner nodes).
  void finish();
  /// finish(), then the bytes OcTree::writeBinaryData writes (the map/octomap payload), valid
  /// until the next call. The stream holds the tree's shape and its leaves' occupied/free states,
  /// a pre-order record per inner node, so a subtree's bytes are one contiguous piece: a
  /// depth-kSerialDepth subtree's piece is copied from the previous call's bytes unless the
  /// subtree changed shape or a voxel in it changed state since (then it is written again).
  const std::vector<std::uint8_t>& write_binary_data();

  const octomap::OcTree& tree() const { return tree_; }
  /// The occupied voxels as the seen-through walk sees them (tests, benchmarks).
  const OccupiedIndex& occupied_index() const { return index_; }
  /// The occupied voxels see_through may clear: the stale ones (see_through_after >= 0), else all.
  const OccupiedIndex& see_through_candidates() const { return stale_rule() ? stale_ : index_; }
  /// Memory of the stale bookkeeping [bytes]: last hits (8^3 blocks ever hit, 2 KB each) and the
  /// hits of the frames not yet see_through_after old.
  std::size_t see_through_memory_bytes() const;
  /// Writing voxels through this bypasses the counts, the journal, the voxel indices and the
  /// pieces write_binary_data() reuses.
  octomap::OcTree& tree() { return tree_; }
  const MapperConfig& config() const { return cfg_; }
  std::size_t frames() const { return frames_; }
  /// OcTree::memoryUsage() without its full-tree walk (inner nodes are counted as they appear).
  std::size_t memory_bytes() const;
  /// Occupied / free voxel counts, maintained per update (plain mode: counted by a tree walk).
  VoxelCounts voxel_counts() const;
  /// Occupied / free voxels counted by walking the tree (tests; what voxel_counts() must equal).
  VoxelCounts count_voxels() const;

  /// Occupancy flips since `cursor` (0 = since the start), in the order they happened. The span
  /// is valid until the next insert(). Plain mode records nothing (complete = false).
  ChangeBatch changes_since(std::uint64_t cursor) const;
  std::uint64_t change_cursor() const { return journal_base_ + journal_.size(); }
  bool records_changes() const { return !cfg_.plain; }
  /// Occupied voxel centres (pruned leaves expanded). The box version holds the voxels whose key
  /// lies in the box's key range, in Morton order (plain mode: octree leaves overlapping the box).
  std::vector<Eigen::Vector3f> occupied_centres() const;
  std::vector<Eigen::Vector3f> occupied_centres(const Eigen::Vector3f& lo,
                                                const Eigen::Vector3f& hi) const;

 private:
  InsertResult insert_plain(const std::vector<Eigen::Vector3f>& points,
                            const Eigen::Vector3f& origin);
  enum class Update { Hit, Miss, SeenThrough };
  void update_sorted(const std::vector<std::uint64_t>& morton_keys, Update op, InsertResult& r);
  void note(const octomap::OcTreeKey& k, VoxelState from, VoxelState to, std::size_t voxels);
  bool stale_rule() const { return cfg_.see_through && cfg_.see_through_after >= 0; }
  void age(double stamp);
  void unstale(const octomap::OcTreeKey& k);  ///< clear k's stale bit (and count) if set
  void trim_journal();
  void finish_touched();
  struct SerialPiece {
    std::uint64_t code;  ///< Morton code of a depth-kSerialDepth node
    std::uint32_t offset, size;
  };
  struct SerialCursor {
    const std::vector<SerialPiece>& pieces;  ///< of the previous call, ascending codes
    const std::vector<std::uint8_t>& bytes;  ///< of the previous call
    std::size_t piece, dirty;
  };
  void write_node(const octomap::OcTreeNode* node, int depth, std::uint64_t code,
                  std::vector<std::uint8_t>& out, SerialCursor& cur);

  MapperConfig cfg_;
  octomap::OcTree tree_;
  std::size_t frames_{0};
  bool dirty_{false};
  VoxelCounts counts_;
  std::size_t inner_nodes_{0};  ///< nodes with children (memory_bytes())
  std::vector<VoxelChange> journal_;
  std::uint64_t journal_base_{0};  ///< cursor of journal_[0]
  // Scratch buffers reused across frames (no per-frame allocation once warm).
  std::vector<std::uint64_t> occ_, free_, through_, probe_, sort_tmp_;
  /// Morton codes of the parents (depth 15) of the voxels updated since the last finish()
  std::vector<std::uint64_t> touched_;
  void touch(std::uint64_t m) {  // (keys come sorted: most repeats are the previous one)
    if (touched_.empty() || touched_.back() != m >> 3) touched_.push_back(m >> 3);
  }
  static constexpr std::size_t kMaxTouched = std::size_t{1} << 22;  ///< 32 MB
  bool finish_all_{false};  ///< touched_ overflowed: the next finish() walks the whole tree
  /// write_binary_data(): the last two streams and where their depth-kSerialDepth subtrees
  /// (8^3 voxels) lie in them, and the codes of the subtrees marked since (all: everything).
  static constexpr int kSerialDepth = 13;
  std::array<std::vector<std::uint8_t>, 2> serial_bytes_;  ///< this call's and the last one's
  std::array<std::vector<SerialPiece>, 2> serial_index_;
  unsigned serial_cur_{0};
  std::vector<std::uint64_t> serial_dirty_;
  bool serial_all_dirty_{true};
  void serial_mark(std::uint64_t code) {  // (updates come sorted: most repeats are adjacent)
    if (serial_dirty_.empty() || serial_dirty_.back() != code) serial_dirty_.push_back(code);
  }
  OccupiedIndex index_;            ///< occupied voxels (seen-through walk, detector box queries)
  SeeThroughBound bound_;          ///< where rays can first meet index_ (see_through_bound)
  std::uint64_t bound_cursor_{0};  ///< journal cursor bound_ holds the changes up to
  /// see_through_after: each voxel's last hit, the occupied voxels not hit for that long
  /// (stale_: a hit or turning free clears the bit, age() sets it), the Morton-sorted hits of the
  /// frames not aged yet, the voxels gone stale since bound_ last took them (or bound_ is out
  /// of date: bound_dirty_).
  LastHitIndex last_hit_;
  OccupiedIndex stale_;
  struct HitFrame {
    double stamp;  ///< [s]
    std::uint32_t frame;
    std::vector<std::uint64_t> keys;
  };
  std::deque<HitFrame> hit_frames_;
  std::vector<std::vector<std::uint64_t>> spare_keys_;  ///< aged frames' buffers, reused
  std::vector<octomap::OcTreeKey> newly_stale_;
  bool bound_dirty_{false};
  std::size_t stale_count_{0};
  /// Voxels whose log-odds sit at the upper / lower clamp: a hit / miss would change nothing.
  OccupiedIndex clamped_hit_, clamped_miss_;
  std::vector<std::uint32_t> valid_;
  /// update_sorted(): keys left after the clamped-bit skip, and the nodes of one depth: node,
  /// the keys below it [begin, end) in cand_, how it came to be (Existing/Created/Expanded).
  struct Group {
    octomap::OcTreeNode* node;
    std::uint32_t begin, end;
    std::uint8_t state;
    VoxelState before;  ///< Expanded: state of the pruned value
  };
  std::vector<std::uint64_t> cand_;
  std::vector<Group> groups_, next_groups_;
  struct LevelNode {
    octomap::OcTreeNode* node;
    std::uint64_t code;  ///< Morton code at its depth
  };
  std::array<std::vector<LevelNode>, 16> levels_;  ///< finish_touched(): nodes per depth
  octomap::KeyRay ray_;
};

}  // namespace peral::mapping
