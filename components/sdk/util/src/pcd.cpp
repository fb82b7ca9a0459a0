#include "peral/util/pcd.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string_view>

#include "peral/util/atomic_file.hpp"
#include "peral/util/lzf.hpp"

namespace peral::util {
namespace {

constexpr std::size_t kMaxFields = 1024;
constexpr std::uint64_t kMaxCount = 1u
                                    << 20;  // COUNT per field; keeps point sizes far from overflow

struct Field {
  std::string name;
  std::uint64_t size{4}, count{1};
  char type{'F'};
  std::uint64_t offset{
      0};  ///< [bytes] of the field within one point (sum of the previous size * count)
  std::uint64_t column{0};  ///< first whitespace-separated column of the field (ascii)
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t points{0}, point_bytes{0}, columns{0};
  PcdEncoding enc{PcdEncoding::Binary};
  std::size_t data_line{0};        ///< line number of DATA
  std::size_t body{0};             ///< byte offset of the first data byte
  int xyz[3]{-1, -1, -1};          ///< field index of x, y, z
  std::vector<std::size_t> extra;  ///< field indices read into PcdCloud::extra (COUNT 1, named)
};

// Line cursor over a byte buffer; numbers lines from 1.
class Lines {
 public:
  Lines(const std::uint8_t* d, std::size_t n) : d_(reinterpret_cast<const char*>(d)), n_(n) {}
  bool next(std::string_view& line) {
    if (pos_ >= n_) return false;
    const void* nl = std::memchr(d_ + pos_, '\n', n_ - pos_);
    const std::size_t end = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - d_) : n_;
    line = std::string_view(d_ + pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = nl ? end + 1 : n_;
    ++no_;
    return true;
  }
  std::size_t line_no() const { return no_; }
  std::size_t pos() const { return pos_; }

 private:
  const char* d_;
  std::size_t n_, pos_{0}, no_{0};
};

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string o(s);
  std::transform(o.begin(), o.end(), o.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return o;
}

// A token as it may appear in a message: at most 40 characters, non-printable bytes as \xNN.
std::string shown(std::string_view t) {
  std::string o;
  for (std::size_t i = 0; i < t.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    if (std::isprint(c)) {
      o.push_back(static_cast<char>(c));
    } else {
      static const char* hex = "0123456789abcdef";
      o += "\\x";
      o.push_back(hex[c >> 4]);
      o.push_back(hex[c & 15]);
    }
  }
  return t.size() > 40 ? o + "..." : o;
}

bool parse_uint(std::string_view t, std::uint64_t& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_real(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r =
      std::from_chars(t.data(), t.data() + t.size(), v);  // also "nan", "inf" (PCL writes nan)
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty();
}

template <class T>
double load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// One scalar of a (validated) field type.
double value(const std::uint8_t* p, const Field& f) {
  switch (f.type) {
    case 'F':
      return f.size == 4 ? load<float>(p) : load<double>(p);
    case 'I':
      switch (f.size) {
        case 1:
          return load<std::int8_t>(p);
        case 2:
          return load<std::int16_t>(p);
        case 4:
          return load<std::int32_t>(p);
        default:
          return load<std::int64_t>(p);
      }
    default:
      switch (f.size) {
        case 1:
          return load<std::uint8_t>(p);
        case 2:
          return load<std::uint16_t>(p);
        case 4:
          return load<std::uint32_t>(p);
        default:
          return load<std::uint64_t>(p);
      }
  }
}

class Reader {
 public:
  Reader(const std::uint8_t* d, std::size_t n, const std::string& name, const PcdReadOptions& opt)
      : d_(d), n_(n), name_(name), opt_(opt) {}

  PcdCloud run() {
    if (!header()) return std::move(out_);
    for (std::size_t i : h_.extra) extra_out_.push_back(&out_.extra[h_.fields[i].name]);
    extra_val_.assign(h_.extra.size(), 0.0);
    if (!body()) return std::move(out_);
    out_.ok = true;
    return std::move(out_);
  }

 private:
  bool fail(std::size_t line, const std::string& what) {
    out_.ok = false;
    out_.points.clear();
    out_.extra.clear();
    std::string e =
        name_;  // built by appends: GCC 12 -O3 flags the one-expression form (-Wrestrict)
    if (line) {
      e += ':';
      e += std::to_string(line);
    }
    e += ": ";
    e += what;
    out_.error = std::move(e);
    return false;
  }

  // 1. Header: strict key/value lines up to DATA; every number checked, duplicate keys refused.
  bool header() {
    Lines lines(d_, n_);
    std::string_view line;
    std::vector<std::uint64_t> sizes, counts;
    std::vector<char> types;
    std::uint64_t width = 0, height = 1;
    bool have_width = false, have_points = false, have_data = false;
    std::vector<std::string> seen;
    std::size_t size_line = 0, type_line = 0, count_line = 0, fields_line = 0, points_line = 0;
    while (!have_data && lines.next(line)) {
      const std::size_t L = lines.line_no();
      const auto tok = split(line);
      if (tok.empty() || tok[0][0] == '#') continue;
      const std::string key = lower(tok[0]);
      if (std::find(seen.begin(), seen.end(), key) != seen.end())
        return fail(L, "header key '" + key + "' appears twice");
      seen.push_back(key);
      const std::size_t nv = tok.size() - 1;
      auto one_uint = [&](std::uint64_t& v) {
        if (nv != 1 || !parse_uint(tok[1], v))
          return fail(L, key + " must be one non-negative integer, got '" +
                             shown(line.substr(tok[0].size())) + "'");
        return true;
      };
      if (key == "version" || key == "viewpoint") continue;
      if (key == "fields") {
        if (nv == 0 || nv > kMaxFields)
          return fail(L, "FIELDS must list 1.." + std::to_string(kMaxFields) + " names");
        for (std::size_t i = 1; i < tok.size(); ++i) h_.fields.push_back({std::string(tok[i])});
        fields_line = L;
      } else if (key == "size" || key == "count") {
        auto& dst = key == "size" ? sizes : counts;
        (key == "size" ? size_line : count_line) = L;
        for (std::size_t i = 1; i < tok.size(); ++i) {
          std::uint64_t v = 0;
          const bool ok =
              parse_uint(tok[i], v) &&
              (key == "size" ? (v == 1 || v == 2 || v == 4 || v == 8) : (v >= 1 && v <= kMaxCount));
          if (!ok)
            return fail(L, key == "size" ? "SIZE '" + shown(tok[i]) + "' is not 1, 2, 4 or 8"
                                         : "COUNT '" + shown(tok[i]) + "' is not in 1.." +
                                               std::to_string(kMaxCount));
          dst.push_back(v);
        }
      } else if (key == "type") {
        type_line = L;
        for (std::size_t i = 1; i < tok.size(); ++i) {
          const char t =
              tok[i].size() == 1
                  ? static_cast<char>(std::toupper(static_cast<unsigned char>(tok[i][0])))
                  : '?';
          if (t != 'F' && t != 'I' && t != 'U')
            return fail(L, "TYPE '" + shown(tok[i]) + "' is not F, I or U");
          types.push_back(t);
        }
      } else if (key == "width") {
        if (!one_uint(width)) return false;
        have_width = true;
      } else if (key == "height") {
        if (!one_uint(height)) return false;
      } else if (key == "points") {
        if (!one_uint(h_.points)) return false;
        have_points = true;
        points_line = L;
      } else if (key == "data") {
        const std::string kind = nv == 1 ? lower(tok[1]) : "";
        if (kind == "ascii")
          h_.enc = PcdEncoding::Ascii;
        else if (kind == "binary")
          h_.enc = PcdEncoding::Binary;
        else if (kind == "binary_compressed")
          h_.enc = PcdEncoding::BinaryCompressed;
        else
          return fail(L, "DATA must be ascii, binary or binary_compressed, got '" +
                             shown(line.substr(tok[0].size())) + "'");
        have_data = true;
        h_.data_line = L;
      } else {
        return fail(L, "unknown header key '" + shown(tok[0]) + "' (not a PCD file?)");
      }
    }
    if (!have_data) return fail(0, "no DATA line in the header (not a PCD file?)");
    h_.body = lines.pos();
    if (h_.fields.empty()) return fail(0, "no FIELDS line in the header");
    const std::size_t nf = h_.fields.size();
    if (sizes.size() != nf)
      return fail(size_line, "SIZE has " + std::to_string(sizes.size()) + " values for " +
                                 std::to_string(nf) + " FIELDS");
    if (types.size() != nf)
      return fail(type_line, "TYPE has " + std::to_string(types.size()) + " values for " +
                                 std::to_string(nf) + " FIELDS");
    if (counts.empty()) counts.assign(nf, 1);
    if (counts.size() != nf)
      return fail(count_line, "COUNT has " + std::to_string(counts.size()) + " values for " +
                                  std::to_string(nf) + " FIELDS");
    // 2. Layout: offsets and columns (sizes <= 8, counts <= 2^20, fields <= 1024: no overflow).
    for (std::size_t i = 0; i < nf; ++i) {
      Field& f = h_.fields[i];
      f.size = sizes[i], f.type = types[i], f.count = counts[i];
      if (f.type == 'F' && f.size != 4 && f.size != 8)
        return fail(type_line, "field '" + f.name + "' is TYPE F with SIZE " +
                                   std::to_string(f.size) + " (4 or 8 expected)");
      f.offset = h_.point_bytes, f.column = h_.columns;
      h_.point_bytes += f.size * f.count;
      h_.columns += f.count;
    }
    for (int a = 0; a < 3; ++a) {
      const std::string want(1, "xyz"[a]);
      for (std::size_t i = 0; i < nf; ++i) {
        if (h_.fields[i].name != want) continue;
        if (h_.xyz[a] >= 0) return fail(fields_line, "field '" + want + "' appears twice");
        if (h_.fields[i].count != 1)
          return fail(count_line, "field '" + want + "' has COUNT " +
                                      std::to_string(h_.fields[i].count) + " (1 expected)");
        h_.xyz[a] = static_cast<int>(i);
      }
      if (h_.xyz[a] < 0) return fail(fields_line, "missing field '" + want + "'");
    }
    // Other fields are read by name: a name must be unambiguous ('_' is PCL's padding, skipped).
    for (std::size_t i = 0; i < nf; ++i) {
      const Field& f = h_.fields[i];
      if (f.count != 1 || f.name == "_" || f.name == "x" || f.name == "y" || f.name == "z")
        continue;
      for (std::size_t j : h_.extra)
        if (h_.fields[j].name == f.name)
          return fail(fields_line, "field '" + shown(f.name) + "' appears twice");
      h_.extra.push_back(i);
    }
    // 3. Point count: POINTS, else WIDTH * HEIGHT; both given must agree.
    if (have_width && height != 0 && width > UINT64_MAX / height)
      return fail(0, "WIDTH * HEIGHT overflows");
    if (!have_points && !have_width) return fail(0, "neither POINTS nor WIDTH in the header");
    if (!have_points)
      h_.points = width * height;
    else if (have_width && width * height != h_.points)
      return fail(points_line,
                  "POINTS " + std::to_string(h_.points) +
                      " disagrees with WIDTH * HEIGHT = " + std::to_string(width * height));
    out_.declared = static_cast<std::size_t>(std::min<std::uint64_t>(h_.points, SIZE_MAX));
    out_.encoding = h_.enc;
    keep_every_ = opt_.max_points && h_.points > opt_.max_points
                      ? (h_.points + opt_.max_points - 1) / opt_.max_points
                      : 1;
    return true;
  }

  bool body() {
    const std::uint64_t avail = n_ - h_.body;
    switch (h_.enc) {
      case PcdEncoding::Ascii:
        return ascii();
      case PcdEncoding::Binary: {
        if (h_.points > avail / h_.point_bytes) return fail(h_.data_line, promised(avail));
        reserve(avail / h_.point_bytes);
        for (std::uint64_t i = 0; i < h_.points; i += keep_every_) {
          const std::uint8_t* p = d_ + h_.body + i * h_.point_bytes;
          for (std::size_t k = 0; k < h_.extra.size(); ++k)
            extra_val_[k] = value(p + extra(k).offset, extra(k));
          push(value(p + field(0).offset, field(0)), value(p + field(1).offset, field(1)),
               value(p + field(2).offset, field(2)));
        }
        return true;
      }
      case PcdEncoding::BinaryCompressed:
        return compressed(avail);
    }
    return false;
  }

  std::string promised(std::uint64_t avail) const {
    return "data truncated: header promises " + std::to_string(h_.points) + " points of " +
           std::to_string(h_.point_bytes) + " bytes, but only " + std::to_string(avail) +
           " bytes of data follow";
  }

  // binary_compressed: u32 compressed size, u32 raw size, LZF data; raw = each field's column in
  // turn.
  bool compressed(std::uint64_t avail) {
    if (avail < 8) return fail(h_.data_line, "binary_compressed data lacks its 8-byte size prefix");
    std::uint32_t comp = 0, raw = 0;
    std::memcpy(&comp, d_ + h_.body, 4);
    std::memcpy(&raw, d_ + h_.body + 4, 4);
    if (comp > avail - 8)
      return fail(h_.data_line, "compressed size " + std::to_string(comp) + " exceeds the " +
                                    std::to_string(avail - 8) + " bytes present");
    if (h_.points > UINT32_MAX / h_.point_bytes || h_.points * h_.point_bytes != raw)
      return fail(h_.data_line, "uncompressed size " + std::to_string(raw) +
                                    " is not POINTS * point size = " + std::to_string(h_.points) +
                                    " * " + std::to_string(h_.point_bytes));
    if (raw > static_cast<std::uint64_t>(comp) * lzf::kMaxExpansion)
      return fail(h_.data_line, "uncompressed size " + std::to_string(raw) + " cannot come from " +
                                    std::to_string(comp) + " LZF bytes");
    std::vector<std::uint8_t> buf(raw);
    if (!lzf::decompress(d_ + h_.body + 8, comp, buf))
      return fail(h_.data_line, "corrupt LZF data");
    reserve(h_.points);
    const std::uint8_t* col[3];
    for (int a = 0; a < 3; ++a) col[a] = buf.data() + h_.points * field(a).offset;
    std::vector<const std::uint8_t*> ecol;
    for (std::size_t k = 0; k < h_.extra.size(); ++k)
      ecol.push_back(buf.data() + h_.points * extra(k).offset);
    for (std::uint64_t i = 0; i < h_.points; i += keep_every_) {
      for (std::size_t k = 0; k < ecol.size(); ++k)
        extra_val_[k] = value(ecol[k] + i * extra(k).size, extra(k));
      push(value(col[0] + i * field(0).size, field(0)), value(col[1] + i * field(1).size, field(1)),
           value(col[2] + i * field(2).size, field(2)));
    }
    return true;
  }

  bool ascii() {
    Lines lines(d_ + h_.body, n_ - h_.body);
    std::string_view line;
    std::uint64_t rows = 0;
    reserve((n_ - h_.body) / (2 * h_.columns));  // a row needs at least 2 bytes per column
    double xyz[3] = {0, 0, 0};
    // What each column feeds: -1 nothing, 0..2 x/y/z, 3 + k extra field k.
    std::vector<int> role(h_.columns, -1);
    for (int a = 0; a < 3; ++a) role[field(a).column] = a;
    for (std::size_t k = 0; k < h_.extra.size(); ++k)
      role[extra(k).column] = 3 + static_cast<int>(k);
    while (lines.next(line)) {
      const std::size_t L = h_.data_line + lines.line_no();
      const auto tok = split(line);
      if (tok.empty()) continue;
      if (rows == h_.points)
        return fail(L, "more data rows than POINTS " + std::to_string(h_.points));
      if (tok.size() != h_.columns)
        return fail(L, "point " + std::to_string(rows) + " has " + std::to_string(tok.size()) +
                           " values, expected " + std::to_string(h_.columns));
      for (std::size_t c = 0; c < tok.size(); ++c) {
        double v = 0;
        if (!parse_real(tok[c], v))
          return fail(L, "field '" + field_of_column(c) + "' value '" + shown(tok[c]) +
                             "' is not a number");
        if (role[c] >= 3)
          extra_val_[static_cast<std::size_t>(role[c] - 3)] = v;
        else if (role[c] >= 0)
          xyz[role[c]] = v;
      }
      if (rows % keep_every_ == 0) push(xyz[0], xyz[1], xyz[2]);
      ++rows;
    }
    if (rows < h_.points)
      return fail(h_.data_line + lines.line_no(), "header says " + std::to_string(h_.points) +
                                                      " points, data has " + std::to_string(rows));
    return true;
  }

  std::string field_of_column(std::size_t c) const {
    for (const auto& f : h_.fields)
      if (c < f.column + f.count) return f.name;
    return "?";
  }
  const Field& field(int a) const { return h_.fields[static_cast<std::size_t>(h_.xyz[a])]; }
  const Field& extra(std::size_t k) const { return h_.fields[h_.extra[k]]; }
  void reserve(std::uint64_t bound) {
    const auto n =
        static_cast<std::size_t>(std::min<std::uint64_t>(bound, h_.points / keep_every_ + 1));
    out_.points.reserve(n);
    for (auto* e : extra_out_) e->reserve(n);
  }
  void push(double x, double y, double z) {
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      out_.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      for (std::size_t k = 0; k < extra_out_.size(); ++k)
        extra_out_[k]->push_back(static_cast<float>(extra_val_[k]));
    } else {
      ++out_.non_finite;
    }
  }

  const std::uint8_t* d_;
  std::size_t n_;
  const std::string& name_;
  const PcdReadOptions& opt_;
  Header h_;
  std::uint64_t keep_every_{1};
  PcdCloud out_;
  std::vector<std::vector<float>*> extra_out_;  ///< out_.extra's vector of each h_.extra field
  std::vector<double> extra_val_;               ///< the current point's extra values
};

const char* kind(PcdEncoding e) {
  switch (e) {
    case PcdEncoding::Ascii:
      return "ascii";
    case PcdEncoding::Binary:
      return "binary";
    case PcdEncoding::BinaryCompressed:
      return "binary_compressed";
  }
  return "binary";
}

template <class T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

PcdCloud parse_pcd(const std::uint8_t* data, std::size_t n, const std::string& name,
                   const PcdReadOptions& opt) {
  static const std::uint8_t kEmpty = 0;
  return Reader(data ? data : &kEmpty, data ? n : 0, name, opt).run();
}

PcdCloud read_pcd(const std::string& path, const PcdReadOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    PcdCloud r;
    r.error = path + ": cannot open";
    return r;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  if (in.bad()) {
    PcdCloud r;
    r.error = path + ": read error";
    return r;
  }
  return parse_pcd(bytes.data(), bytes.size(), path, opt);
}

std::string check_pcd_write(const std::vector<Eigen::Vector3f>& pts, const PcdWriteOptions& opt) {
  if (opt.comment.find_first_of("\r\n") != std::string::npos) return "PCD comment must be one line";
  if (opt.encoding == PcdEncoding::BinaryCompressed &&
      pts.size() > UINT32_MAX / (4 * (3 + opt.extra.size())))
    return "too many points for binary_compressed (its sizes are 32-bit)";
  std::vector<std::string> names{"x", "y", "z"};
  for (const auto& f : opt.extra) {
    const bool token =
        !f.name.empty() && std::all_of(f.name.begin(), f.name.end(),
                                       [](unsigned char c) { return std::isgraph(c) != 0; });
    if (!token) return "PCD field name '" + shown(f.name) + "' is not one printable word";
    if (std::find(names.begin(), names.end(), f.name) != names.end())
      return "PCD field '" + f.name + "' given twice";
    if (f.values.size() != pts.size())
      return "PCD field '" + f.name + "' has " + std::to_string(f.values.size()) + " values for " +
             std::to_string(pts.size()) + " points";
    names.push_back(f.name);
  }
  return "";
}

std::string encode_pcd(const std::vector<Eigen::Vector3f>& pts, const PcdWriteOptions& opt) {
  const std::string n = std::to_string(pts.size());
  std::string names = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  for (const auto& f : opt.extra)
    names += " " + f.name, sizes += " 4", types += " F", counts += " 1";
  std::string s = "# .PCD v0.7 - Point Cloud Data file format\n";
  if (!opt.comment.empty()) s += "# " + opt.comment + "\n";
  s += "VERSION 0.7\nFIELDS " + names + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
       counts + "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " +
       kind(opt.encoding) + "\n";
  const std::size_t nf = 3 + opt.extra.size();
  // Field j of point i (a missing extra value, which check_pcd_write refuses, is NaN).
  auto at = [&](std::size_t i, std::size_t j) {
    if (j < 3) return pts[i][static_cast<int>(j)];
    const auto& v = opt.extra[j - 3].values;
    return i < v.size() ? v[i] : std::numeric_limits<float>::quiet_NaN();
  };
  switch (opt.encoding) {
    case PcdEncoding::Ascii: {
      char buf[64];
      for (std::size_t i = 0; i < pts.size(); ++i) {
        for (std::size_t j = 0; j < nf; ++j) {
          const auto r = std::to_chars(buf, buf + sizeof buf,
                                       at(i, j));  // shortest text that reads back exactly
          s.append(buf, r.ptr);
          s.push_back(j + 1 < nf ? ' ' : '\n');
        }
      }
      break;
    }
    case PcdEncoding::Binary:
      s.reserve(s.size() + 4 * nf * pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i)
        for (std::size_t j = 0; j < nf; ++j) append(s, at(i, j));
      break;
    case PcdEncoding::BinaryCompressed: {
      std::string raw;  // column by column: all x, then all y, all z, then each extra field
      raw.reserve(4 * nf * pts.size());
      for (std::size_t j = 0; j < nf; ++j)
        for (std::size_t i = 0; i < pts.size(); ++i) append(raw, at(i, j));
      const auto comp =
          lzf::compress(reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size());
      append(s, static_cast<std::uint32_t>(comp.size()));
      append(s, static_cast<std::uint32_t>(raw.size()));
      s.append(reinterpret_cast<const char*>(comp.data()), comp.size());
      break;
    }
  }
  return s;
}

std::string encode_pcd(const std::vector<Eigen::Vector3f>& pts, PcdEncoding enc) {
  PcdWriteOptions opt;
  opt.encoding = enc;
  return encode_pcd(pts, opt);
}

bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts,
               const PcdWriteOptions& opt, std::string* why) {
  if (const std::string bad = check_pcd_write(pts, opt); !bad.empty()) {
    if (why) *why = path + ": " + bad;
    return false;
  }
  return write_file_atomic(path, encode_pcd(pts, opt), why);
}

bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts, std::string* why,
               PcdEncoding enc) {
  PcdWriteOptions opt;
  opt.encoding = enc;
  return write_pcd(path, pts, opt, why);
}

}  // namespace peral::util
