#include "peral/recording/ros2msg.hpp"

#include <algorithm>
#include <cctype>

namespace peral::recording {
namespace {

std::vector<std::string> tokenize(const std::string& s) {
  std::vector<std::string> t;
  std::size_t i = 0;
  while (i < s.size()) {
    char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      auto e = s.find("*/", i + 2);
      i = e == std::string::npos ? s.size() : e + 2;
      continue;
    }
    if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }  // #include: files are added separately
    if (c == ':' && i + 1 < s.size() && s[i + 1] == ':') {
      t.emplace_back("::");
      i += 2;
      continue;
    }
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_' ||
                              s[j] == '.' || (j == i && s[j] == '-')))
        ++j;
      t.push_back(s.substr(i, j - i));
      i = j;
      continue;
    }
    t.emplace_back(1, c);
    ++i;
  }
  return t;
}

std::string primitive(const std::string& idl) {
  static const std::map<std::string, std::string> m = {
      {"boolean", "bool"},   {"octet", "byte"},    {"char", "char"},     {"int8", "int8"},
      {"uint8", "uint8"},    {"int16", "int16"},   {"uint16", "uint16"}, {"int32", "int32"},
      {"uint32", "uint32"},  {"int64", "int64"},   {"uint64", "uint64"}, {"float", "float32"},
      {"double", "float64"}, {"string", "string"}, {"short", "int16"},   {"long", "int32"},
      {"wstring", "wstring"}};
  auto it = m.find(idl);
  return it == m.end() ? "" : it->second;
}

// "a::msg::B" -> "a/msg/B"
std::string slash_name(const std::vector<std::string>& parts) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? "/" : "") + parts[i];
  return s;
}
// "a/msg/B" -> "a/B" (how .msg files refer to other packages' types)
std::string short_name(const std::string& full) {
  auto a = full.find('/'), b = full.rfind('/');
  return a == b ? full : full.substr(0, a) + full.substr(b);
}

struct Parser {
  const std::vector<std::string>& t;
  std::size_t i{0};
  std::string err;
  bool more() const { return i < t.size(); }
  const std::string& peek() const {
    static const std::string end;
    return i < t.size() ? t[i] : end;
  }
  std::string take() { return i < t.size() ? t[i++] : std::string(); }
  bool expect(const std::string& s) {
    if (peek() == s) {
      ++i;
      return true;
    }
    if (err.empty())
      err = "expected '" + s + "' before '" + peek() + "' (token " + std::to_string(i) + ")";
    return false;
  }
  // A scoped name: ident (:: ident)*
  std::vector<std::string> scoped() {
    std::vector<std::string> parts{take()};
    while (peek() == "::") {
      ++i;
      parts.push_back(take());
    }
    return parts;
  }
};

}  // namespace

bool Ros2MsgCatalog::add_idl(const std::string& source, const std::string& idl,
                             std::string* error) {
  auto tokens = tokenize(idl);
  Parser p{tokens, 0, {}};
  std::vector<std::string> scope;
  std::vector<int> depth_kind;  // 0 module
  auto bad = [&](const std::string& why) {
    if (error) *error = source + ": " + (p.err.empty() ? why : p.err);
    return false;
  };
  while (p.more()) {
    std::string tok = p.take();
    if (tok == "module") {
      scope.push_back(p.take());
      if (!p.expect("{")) return bad("");
    } else if (tok == "}") {
      if (scope.empty()) return bad("unbalanced '}'");
      scope.pop_back();
      if (!p.expect(";")) return bad("");
    } else if (tok == "const") {
      std::string type = primitive(p.take());
      std::string name = p.take();
      if (!p.expect("=")) return bad("");
      std::string value;
      while (p.more() && p.peek() != ";") value += p.take();
      if (!p.expect(";")) return bad("");
      // module <Type>_Constants { const ... } -> constants of <Type>
      if (scope.empty() || type.empty()) return bad("unsupported const " + name);
      const std::string& mod = scope.back();
      const std::string suffix = "_Constants";
      if (mod.size() > suffix.size() &&
          mod.compare(mod.size() - suffix.size(), suffix.size(), suffix) == 0) {
        auto owner = scope;
        owner.back() = mod.substr(0, mod.size() - suffix.size());
        structs_[slash_name(owner)].constants.push_back(type + " " + name + "=" + value);
      }
    } else if (tok == "struct") {
      auto full = scope;
      full.push_back(p.take());
      Struct& s = structs_[slash_name(full)];
      if (!p.expect("{")) return bad("");
      while (p.more() && p.peek() != "}") {
        Field f;
        std::string type_tok = p.peek();
        if (type_tok == "sequence") {
          p.take();
          if (!p.expect("<")) return bad("");
          auto inner = p.scoped();
          std::string bound;
          if (p.peek() == ",") {
            p.take();
            bound = p.take();
          }
          if (!p.expect(">")) return bad("");
          std::string prim = inner.size() == 1 ? primitive(inner[0]) : "";
          if (prim.empty()) f.nested = slash_name(inner);
          f.type = (prim.empty() ? short_name(f.nested) : prim) +
                   (bound.empty() ? "[]" : "[<=" + bound + "]");
        } else {
          auto parts = p.scoped();
          if (parts.size() == 2 && parts[0] == "unsigned") parts = {"u" + parts[1]};
          std::string prim = parts.size() == 1 ? primitive(parts[0]) : "";
          if (prim.empty()) {
            f.nested = slash_name(parts);
            f.type = short_name(f.nested);
          } else {
            f.type = prim;
          }
        }
        f.name = p.take();
        if (!f.name.empty() && f.name[0] == '_') f.name = f.name.substr(1);  // IDL keyword escape
        if (p.peek() == "[") {
          p.take();
          f.type += "[" + p.take() + "]";
          if (!p.expect("]")) return bad("");
        }
        if (!p.expect(";")) return bad("");
        if (f.name.empty()) return bad("member without a name");
        s.fields.push_back(std::move(f));
      }
      if (!p.expect("}") || !p.expect(";")) return bad("");
    } else if (tok == ";") {
      continue;
    } else {
      return bad("unsupported IDL construct '" + tok + "'");
    }
  }
  if (!scope.empty()) return bad("unterminated module " + scope.back());
  return true;
}

std::string Ros2MsgCatalog::definition(const std::string& name) const {
  auto it = structs_.find(name);
  if (it == structs_.end()) return "";
  std::string out;
  for (auto& c : it->second.constants) out += c + "\n";
  for (auto& f : it->second.fields) out += f.type + " " + f.name + "\n";
  return out;
}

void Ros2MsgCatalog::collect(const std::string& name, std::vector<std::string>& order) const {
  auto it = structs_.find(name);
  if (it == structs_.end()) return;
  for (auto& f : it->second.fields) {
    if (f.nested.empty() || std::find(order.begin(), order.end(), f.nested) != order.end())
      continue;
    order.push_back(f.nested);
    collect(f.nested, order);
  }
}

std::string Ros2MsgCatalog::schema(const std::string& name) const {
  if (!structs_.count(name)) return "";
  std::string out = definition(name);
  std::vector<std::string> deps;
  collect(name, deps);
  for (auto& d : deps)
    out +=
        "================================================================================\nMSG: " +
        short_name(d) + "\n" + definition(d);
  return out;
}

std::vector<std::string> Ros2MsgCatalog::names() const {
  std::vector<std::string> n;
  for (auto& [k, v] : structs_)
    if (!v.fields.empty()) n.push_back(k);
  return n;
}

}  // namespace peral::recording
