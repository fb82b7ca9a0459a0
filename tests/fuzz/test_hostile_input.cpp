// Regression tests for the crashes of issue 13 (outside bytes): each input that once crashed or
// misread the stack is refused with a reason, and what is accepted stays inside its buffer.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "harness.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"
#include "peral/util/lzf.hpp"
#include "peral/util/octree_bytes.hpp"
#include "peral/util/pcd.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace peral;

namespace {

std::vector<PointXYZIT> some_points(int n) {
  std::vector<PointXYZIT> v;
  for (int i = 0; i < n; ++i) v.push_back({1.0f + float(i), 2.0f, 3.0f, 4.0f, 0.001f * float(i)});
  return v;
}

std::vector<std::uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

util::PcdCloud parse(const std::string& text) {
  const auto b = bytes(text);
  return util::parse_pcd(b.data(), b.size(), "hostile.pcd");
}

const std::string kHeader = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

}  // namespace

// --- PointCloud2 from another DDS participant --------------------------------------------------

TEST(HostileCloud, HugeFieldOffsetsAreRejected) {
  for (std::uint32_t off : {0x80000000u, 0xFFFFFFF0u, 0xFFFFFFFCu, 0xFFFFFFFFu, 17u}) {
    auto m = make_cloud(some_points(8), "lidar", 0, 0);
    m.fields()[1].offset(off);  // y
    std::string why;
    EXPECT_FALSE(CloudView::make(m, &why)) << "offset " << off;
    EXPECT_NE(why.find("outside point_step"), std::string::npos) << why;
  }
}

TEST(HostileCloud, StepRowStepAndCountCombinationsCannotWrap) {
  auto m = make_cloud(some_points(8), "lidar", 0, 0);
  std::string why;
  m.point_step(0xFFFFFFFFu);  // 8 * (2^32 - 1) would wrap a 32-bit product
  EXPECT_FALSE(CloudView::make(m, &why));
  EXPECT_NE(why.find("34359738360"), std::string::npos) << why;  // the product, unwrapped

  m = make_cloud(some_points(8), "lidar", 0, 0);
  m.width(2), m.height(4), m.row_step(0x80000000u);
  EXPECT_FALSE(CloudView::make(m, &why));
  EXPECT_NE(why.find("row_step"), std::string::npos) << why;

  m = make_cloud(some_points(8), "lidar", 0, 0);
  m.width(0x10000u), m.height(0x10000u);  // 2^32 points: wraps uint32
  EXPECT_FALSE(CloudView::make(m, &why));

  m = make_cloud(some_points(8), "lidar", 0, 0);
  m.fields()[0].count(0);
  EXPECT_FALSE(CloudView::make(m, &why));

  m = make_cloud(some_points(8), "lidar", 0, 0);
  m.fields().push_back(m.fields()[0]);  // a second 'x' far away
  m.fields().back().offset(0x7FFFFFFFu);
  EXPECT_FALSE(CloudView::make(m, &why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;

  m = make_cloud({}, "lidar", 0, 0);
  EXPECT_TRUE(CloudView::make(m, &why)) << why;  // empty clouds stay valid
}

// Random layouts: whatever make() accepts, every accessor stays inside the data.
TEST(HostileCloud, AcceptedViewsNeverReachOutsideTheData) {
  std::mt19937 rng(7);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    sensor_msgs::msg::PointCloud2 m = make_cloud(some_points(4), "lidar", 0, 0);
    auto pick = [&](std::uint32_t small) -> std::uint32_t {
      return static_cast<std::uint32_t>(rng() % 4 == 0 ? rng() : rng() % small);
    };
    m.width(pick(8)), m.height(pick(3)), m.point_step(pick(32)), m.row_step(pick(200));
    for (auto& f : m.fields()) f.offset(pick(32));
    m.data().resize(rng() % 200);
    auto v = CloudView::make(m);
    if (!v) continue;
    ++accepted;
    if (v->size() == 0) continue;
    const std::uint64_t last = (v->size() - 1) * static_cast<std::uint64_t>(m.point_step());
    for (const auto& f : m.fields())  // every field make() accepted lies inside the last point
      EXPECT_LE(last + f.offset() + 4, m.data().size()) << f.name();
    (void)v->point(v->size() - 1);
  }
  EXPECT_GT(accepted, 100);  // the sweep exercised the accepting path too
}

// The path a DDS sample takes: CDR bytes -> PointCloud2 -> CloudView, offsets edited on the wire.
TEST(HostileCloud, SerializedSampleWithHostileOffsetIsRejectedAfterDecoding) {
  auto m = make_cloud(some_points(16), "lidar", 1, 2);
  m.fields()[0].offset(0x80000000u);
  sensor_msgs::msg::PointCloud2PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  sensor_msgs::msg::PointCloud2 back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  std::string why;
  EXPECT_FALSE(CloudView::make(back, &why));
  EXPECT_NE(why.find("'x'"), std::string::npos) << why;
}

// Found by fuzz_cloud_view: the generated type support lets BadParamException escape (it catches
// only NotEnoughMemoryException), which would terminate the DDS reading thread.
TEST(HostileCloud, BadEncapsulationIsARejectedSampleNotAnException) {
  auto m = make_cloud(some_points(2), "lidar", 1, 2);
  sensor_msgs::msg::PointCloud2PubSubType raw;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(raw.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(raw.serialize(&m, &payload));
  payload.data[1] = 0x7F;  // encapsulation kind nobody defined
  sensor_msgs::msg::PointCloud2 back;
  EXPECT_ANY_THROW(raw.deserialize(&payload, &back));
  TotalTypeSupport<sensor_msgs::msg::PointCloud2PubSubType> total;
  EXPECT_FALSE(total.deserialize(&payload, &back));
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> host_type(
      type_ops<sensor_msgs::msg::PointCloud2>().make_type_support());
  EXPECT_FALSE(host_type->deserialize(&payload, &back));  // what the host registers with Fast DDS
}

// Found by the final CI's fuzz.cloud_view (session 2): fastcdr throws BadParamException on a bool
// byte other than 0/1. is_dense is the sample's last member, so its byte is the payload's last.
TEST(HostileCloud, InvalidBoolByteIsARejectedSampleNotAnException) {
  auto m = make_cloud(some_points(2), "lidar", 1, 2);
  sensor_msgs::msg::PointCloud2PubSubType raw;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(raw.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(raw.serialize(&m, &payload));
  ASSERT_GT(payload.length, 4u);
  payload.data[payload.length - 1] = 0x05;  // is_dense: neither false nor true
  sensor_msgs::msg::PointCloud2 back;
  EXPECT_ANY_THROW(raw.deserialize(&payload, &back));
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> host_type(
      type_ops<sensor_msgs::msg::PointCloud2>().make_type_support());
  EXPECT_FALSE(host_type->deserialize(&payload, &back));
}

TEST(HostileCloud, LidarIngestCountsTheRejectAndKeepsRunning) {
  peral::testing::Harness h;
  h.add("lidar_ingest", "ingest", "report_period: 0.5\nmin_points: 1");
  auto& out = h.record<sensor_msgs::msg::PointCloud2>("lidar/points", Qos::sensor());
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  for (std::uint32_t off : {0x80000000u, 0xFFFFFFF0u}) {
    auto bad = make_cloud(some_points(8), "lidar", 1, 0);
    bad.fields()[2].offset(off);
    h.inject("lidar/raw", bad, Qos::sensor());
  }
  h.inject("lidar/raw", make_cloud(some_points(8), "lidar", 2, 0), Qos::sensor());
  h.run_for(0.6);
  EXPECT_EQ(out.size(), 1u);  // the good frame after the bad ones
  ASSERT_FALSE(diag.empty());
  double rejected = -1;
  for (const auto& c : diag.back().msg->counters())
    if (c.name() == "reject_malformed") rejected = c.value();
  EXPECT_EQ(rejected, 2);
  EXPECT_FALSE(h.failed("ingest"));
}

// --- PCD files -----------------------------------------------------------------------------------

TEST(HostilePcd, HeaderClaiming1e14PointsIsAnErrorNotAnAbort) {
  for (const char* kind : {"binary", "ascii", "binary_compressed"}) {
    const auto r =
        parse(kHeader + "WIDTH 100000000000000\nHEIGHT 1\nPOINTS 100000000000000\nDATA " + kind +
              "\n" + std::string(64, '\0'));
    EXPECT_FALSE(r.ok) << kind;
    EXPECT_NE(r.error.find("hostile.pcd:"), std::string::npos) << r.error;
  }
  const auto r =
      parse(kHeader + "WIDTH 100000000000000\nHEIGHT 1\nPOINTS 100000000000000\nDATA binary\n");
  EXPECT_NE(r.error.find("hostile.pcd:9: data truncated: header promises 100000000000000 points"),
            std::string::npos)
      << r.error;
  // WIDTH * HEIGHT that wraps 64 bits
  const auto w = parse(kHeader + "WIDTH 4294967296\nHEIGHT 4294967297\nDATA binary\n");
  EXPECT_NE(w.error.find("overflows"), std::string::npos) << w.error;
}

TEST(HostilePcd, NonNumbersInAsciiDataAreErrorsWithTheLine) {
  const auto r = parse(kHeader + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 abc 6\n");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "hostile.pcd:11: field 'y' value 'abc' is not a number");
  const auto short_row = parse(kHeader + "POINTS 1\nDATA ascii\n1 2\n");
  EXPECT_NE(short_row.error.find(":8: point 0 has 2 values, expected 3"), std::string::npos)
      << short_row.error;
  const auto bad_header = parse(kHeader + "WIDTH -3\nDATA ascii\n");
  EXPECT_NE(bad_header.error.find(":6: width must be one non-negative integer"), std::string::npos)
      << bad_header.error;
  const auto dup = parse(kHeader + "POINTS 1\nPOINTS 2\nDATA ascii\n1 2 3\n");
  EXPECT_NE(dup.error.find(":7: header key 'points' appears twice"), std::string::npos)
      << dup.error;
  const auto nan_ok = parse(kHeader + "POINTS 2\nDATA ascii\nnan nan nan\n1 2 3\n");
  ASSERT_TRUE(nan_ok.ok) << nan_ok.error;
  EXPECT_EQ(nan_ok.points.size(), 1u);
  EXPECT_EQ(nan_ok.non_finite, 1u);
}

TEST(HostilePcd, CompressedSizesThatLieAreRejected) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(0.01f * float(i), 1.0f, -2.0f);
  const std::string good = util::encode_pcd(pts, util::PcdEncoding::BinaryCompressed);
  const std::size_t body = good.find("DATA binary_compressed\n") + 23;
  auto with = [&](std::uint32_t comp, std::uint32_t raw) {
    std::string s = good;
    std::memcpy(s.data() + body, &comp, 4);
    std::memcpy(s.data() + body + 4, &raw, 4);
    return parse(s);
  };
  std::uint32_t comp;
  std::memcpy(&comp, good.data() + body, 4);
  EXPECT_TRUE(with(comp, 6000).ok);
  EXPECT_NE(with(0xFFFFFFFFu, 6000).error.find("exceeds"), std::string::npos);
  EXPECT_NE(with(comp, 0xFFFFFFFFu).error.find("uncompressed size"), std::string::npos);
  EXPECT_NE(with(comp - 1, 6000).error.find("corrupt LZF"), std::string::npos);
  std::string flipped = good;
  flipped[body + 8 + comp / 2] ^= 0x5A;
  const auto f = parse(flipped);  // either refused or decoded to something in bounds; never a crash
  EXPECT_TRUE(!f.ok || f.points.size() + f.non_finite == 500u);
}

TEST(HostilePcd, EveryEncodingRoundTripsExactly) {
  std::vector<Eigen::Vector3f> pts;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50, 50);
  for (int i = 0; i < 3000; ++i)
    pts.emplace_back(u(rng), u(rng), std::round(u(rng)));  // z compresses well
  for (auto enc :
       {util::PcdEncoding::Ascii, util::PcdEncoding::Binary, util::PcdEncoding::BinaryCompressed}) {
    const auto r = parse(util::encode_pcd(pts, enc));
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.points.size(), pts.size());
    EXPECT_EQ(r.encoding, enc);
    for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(r.points[i], pts[i]) << i;
  }
  util::PcdReadOptions every_third{1000};
  EXPECT_EQ(util::parse_pcd(reinterpret_cast<const std::uint8_t*>(util::encode_pcd(pts).data()),
                            util::encode_pcd(pts).size(), "x", every_third)
                .points.size(),
            1000u);
}

TEST(HostilePcd, OtherFieldTypesAndCountsAreSkippedCorrectly) {
  // x as double, an rgb U4, a 3-float normal, y/z as int16: offsets must follow SIZE * COUNT.
  std::string s =
      "FIELDS x rgb normal y z\nSIZE 8 4 4 2 2\nTYPE F U F I I\nCOUNT 1 1 3 1 1\nPOINTS 1\nDATA "
      "binary\n";
  const double x = 1.5;
  const std::uint32_t rgb = 0xFFFFFFFF;
  const float nrm[3] = {NAN, NAN, NAN};
  const std::int16_t y = -7, z = 300;
  s.append(reinterpret_cast<const char*>(&x), 8).append(reinterpret_cast<const char*>(&rgb), 4);
  s.append(reinterpret_cast<const char*>(nrm), 12)
      .append(reinterpret_cast<const char*>(&y), 2)
      .append(reinterpret_cast<const char*>(&z), 2);
  const auto r = parse(s);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0], Eigen::Vector3f(1.5f, -7.0f, 300.0f));
}

// A survey reference (x y z label height): the one reader gives the extra fields back by name,
// one value per kept point, in every encoding; non-finite points drop their extras with them.
TEST(HostilePcd, ExtraFieldsRoundTripByNameInEveryEncoding) {
  std::vector<Eigen::Vector3f> pts;
  util::PcdWriteOptions opt;
  opt.comment = "label = category, height = m above the floor";
  opt.extra = {{"label", {}}, {"height", {}}};
  for (int i = 0; i < 500; ++i) {
    pts.emplace_back(0.1f * float(i), -0.2f * float(i),
                     i == 7 ? NAN : 0.05f * float(i));  // point 7 is not finite
    opt.extra[0].values.push_back(float(i % 7));
    opt.extra[1].values.push_back(0.01f * float(i));
  }
  for (auto enc :
       {util::PcdEncoding::Ascii, util::PcdEncoding::Binary, util::PcdEncoding::BinaryCompressed}) {
    opt.encoding = enc;
    ASSERT_EQ(util::check_pcd_write(pts, opt), "");
    const std::string bytes = util::encode_pcd(pts, opt);
    EXPECT_NE(bytes.find("FIELDS x y z label height\n"), std::string::npos);
    EXPECT_NE(bytes.find("# label = category"), std::string::npos);
    const auto r = parse(bytes);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.points.size(), 499u);
    EXPECT_EQ(r.non_finite, 1u);
    ASSERT_EQ(r.extra.size(), 2u);
    const auto& lab = r.extra.at("label");
    const auto& h = r.extra.at("height");
    ASSERT_EQ(lab.size(), 499u);
    ASSERT_EQ(h.size(), 499u);
    for (std::size_t k = 0; k < 499; ++k) {
      const int i = k < 7 ? int(k) : int(k) + 1;  // file index of the k-th kept point
      ASSERT_EQ(lab[k], float(i % 7)) << k;
      ASSERT_EQ(h[k], 0.01f * float(i)) << k;
      ASSERT_EQ(r.points[k].x(), 0.1f * float(i)) << k;
    }
  }
}

TEST(HostilePcd, ExtraFieldsOfOtherTypesAndAmbiguousNames) {
  // x y z float, label U1, intensity F8, PCL padding '_' twice, a COUNT 3 normal: only the
  // named scalar fields come back; a name given twice cannot be read by name and is refused.
  std::string s =
      "FIELDS x y z label _ intensity _ normal\nSIZE 4 4 4 1 1 8 2 4\nTYPE F F F U U F U F\n"
      "COUNT 1 1 1 1 1 1 1 3\nPOINTS 1\nDATA binary\n";
  const float xyz[3] = {1, 2, 3};
  const std::uint8_t label = 200, pad1 = 0;
  const double inten = 0.25;
  const std::uint16_t pad2 = 0;
  const float nrm[3] = {0, 0, 1};
  s.append(reinterpret_cast<const char*>(xyz), 12).append(reinterpret_cast<const char*>(&label), 1);
  s.append(reinterpret_cast<const char*>(&pad1), 1)
      .append(reinterpret_cast<const char*>(&inten), 8);
  s.append(reinterpret_cast<const char*>(&pad2), 2).append(reinterpret_cast<const char*>(nrm), 12);
  auto r = parse(s);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.extra.size(), 2u);
  EXPECT_EQ(r.extra.at("label"), std::vector<float>{200.0f});
  EXPECT_EQ(r.extra.at("intensity"), std::vector<float>{0.25f});
  r = parse("FIELDS x y z label label\nSIZE 4 4 4 4 4\nTYPE F F F F F\nPOINTS 0\nDATA ascii\n");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "hostile.pcd:1: field 'label' appears twice");
}

TEST(HostilePcd, WriterRefusesFieldsItCannotDescribe) {
  const std::vector<Eigen::Vector3f> pts(3, Eigen::Vector3f::Zero());
  util::PcdWriteOptions opt;
  opt.extra = {{"label", {1, 2}}};
  EXPECT_EQ(util::check_pcd_write(pts, opt), "PCD field 'label' has 2 values for 3 points");
  opt.extra = {{"z", {1, 2, 3}}};
  EXPECT_EQ(util::check_pcd_write(pts, opt), "PCD field 'z' given twice");
  opt.extra = {{"two words", {1, 2, 3}}};
  EXPECT_NE(util::check_pcd_write(pts, opt).find("not one printable word"), std::string::npos);
  opt.extra.clear();
  opt.comment = "line\nbreak";
  EXPECT_EQ(util::check_pcd_write(pts, opt), "PCD comment must be one line");
  std::string why;
  const auto path = (std::filesystem::temp_directory_path() / "peral_bad_fields.pcd").string();
  EXPECT_FALSE(util::write_pcd(path, pts, opt, &why));
  EXPECT_EQ(why, path + ": PCD comment must be one line");
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(HostilePcd, RealScanFromSharedDataReads) {
  const std::string path =
      std::string(PERAL_SOURCE_DIR) + "/../shared/data/real_scan_pair/251370668.pcd";
  if (!std::ifstream(path)) GTEST_SKIP() << "no ../shared data: " << path;
  const auto r = util::read_pcd(path);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.declared, 69088u);
  EXPECT_EQ(r.points.size() + r.non_finite, 69088u);
}

TEST(HostilePcd, LzfRejectsReferencesOutsideTheOutput) {
  std::vector<std::uint8_t> out(8);
  const std::uint8_t ref_before_start[] = {0x20,
                                           0x05};  // copy 3 bytes from 6 back, nothing written yet
  EXPECT_FALSE(util::lzf::decompress(ref_before_start, 2, out));
  const std::uint8_t long_literal[] = {31, 1, 2};  // 32 literals announced, 2 present
  EXPECT_FALSE(util::lzf::decompress(long_literal, 3, out));
  const std::uint8_t overlong[] = {0, 9, 0xE0, 0xFF,
                                   0x00};  // 1 literal then 264 copied into 8 bytes
  EXPECT_FALSE(util::lzf::decompress(overlong, 5, out));
}

// --- OctoMap bytes (.bt files, map/octomap samples) ---------------------------------------------

namespace {
octomap::OcTree small_tree() {
  octomap::OcTree t(0.1);
  for (int i = 0; i < 50; ++i)
    t.updateNode(octomap::point3d(0.1f * float(i), 0.05f * float(i), 0.3f), true);
  t.updateNode(octomap::point3d(-1, -1, 0), false);
  return t;
}
std::string bt_bytes(const octomap::OcTree& t) {
  std::ostringstream os;
  t.writeBinaryConst(os);
  return os.str();
}
}  // namespace

TEST(HostileOctree, ValidStreamsPassWithTheirNodeCount) {
  const auto t = small_tree();
  const std::string bt = bt_bytes(t);
  const auto c = util::check_octree_file(bytes(bt).data(), bt.size());
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_EQ(c.nodes, t.size());
  EXPECT_EQ(c.consumed, bt.size());
  EXPECT_DOUBLE_EQ(c.resolution, 0.1);
  std::stringstream data;
  t.writeBinaryData(data);
  const auto d = util::check_octree_binary_data(bytes(data.str()).data(), data.str().size());
  ASSERT_TRUE(d.ok) << d.why;
  EXPECT_EQ(d.nodes, t.size());
  std::ostringstream ot;
  t.write(ot);
  const auto full = util::check_octree_file(bytes(ot.str()).data(), ot.str().size());
  ASSERT_TRUE(full.ok) << full.why;
  EXPECT_EQ(full.nodes, t.size());
}

TEST(HostileOctree, ValidHeaderWithGarbageBodyIsRejectedBeforeOctomapSeesIt) {
  const std::string bt = bt_bytes(small_tree());
  const std::size_t body = bt.find("data\n") + 5;
  std::mt19937 rng(11);
  int rejected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string g = bt.substr(0, body);
    for (int i = 0; i < 4096; ++i) g.push_back(static_cast<char>(0xFF & rng()));
    const auto c = util::check_octree_file(bytes(g).data(), g.size());
    if (!c.ok) {
      ++rejected;
      continue;
    }
    std::istringstream in(g);  // what passes is safe for OctoMap and gives the checked node count
    octomap::OcTree t(0.1);
    ASSERT_TRUE(t.readBinary(in));
    EXPECT_EQ(t.size(), c.nodes);
  }
  EXPECT_GT(rejected, 150);
  std::string deep = bt.substr(0, body) + std::string(64, '\xFF');  // every child inner, 32 levels
  const auto c = util::check_octree_file(bytes(deep).data(), deep.size());
  EXPECT_FALSE(c.ok);
  EXPECT_TRUE(c.why.find("depth") != std::string::npos ||
              c.why.find("truncated") != std::string::npos)
      << c.why;
  std::string zero_res = bt;
  zero_res.replace(zero_res.find("res 0.1"), 7, "res 0.0");
  EXPECT_NE(util::check_octree_file(bytes(zero_res).data(), zero_res.size()).why.find("resolution"),
            std::string::npos);
  std::string wrong_size = bt;
  wrong_size.replace(wrong_size.find("size "), 5, "size 9");
  EXPECT_FALSE(util::check_octree_file(bytes(wrong_size).data(), wrong_size.size()).ok);
}
