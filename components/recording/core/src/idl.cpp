#include "antiswing/recording/idl.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>

namespace antiswing::recording {
namespace {

void resolve(const std::string& name, const IdlLoader& load, std::set<std::string>& done,
             std::vector<std::string>& stack, std::string& out) {
  if (done.contains(name)) return;
  if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
    std::string chain;
    for (const auto& s : stack) chain += s + " -> ";
    throw IdlError("IDL include cycle: " + chain + name);
  }
  const auto text = load(name);
  if (!text) {
    throw IdlError("IDL file not found: " + name +
                   (stack.empty() ? std::string() : " (included from " + stack.back() + ")"));
  }
  stack.push_back(name);
  std::istringstream in(*text);
  std::string line, body;
  while (std::getline(in, line)) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i != std::string::npos && line.compare(i, 8, "#include") == 0) {
      const std::size_t a = line.find_first_of("\"<", i + 8);
      const std::size_t b = a == std::string::npos ? a : line.find_first_of("\">", a + 1);
      if (b == std::string::npos)
        throw IdlError(std::string("bad #include line in ").append(name).append(": ").append(line));
      resolve(line.substr(a + 1, b - a - 1), load, done, stack, out);
      continue;
    }
    body += line;
    body += '\n';
  }
  stack.pop_back();
  done.insert(name);
  out += body;
}

// ------------------------------------------------------------------ tokenizer
struct Tok {
  std::string s;
  int line;
};

std::vector<Tok> tokenize(const std::string& t) {
  std::vector<Tok> out;
  int line = 1;
  for (std::size_t i = 0; i < t.size();) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if ((c == '/' && i + 1 < t.size() && t[i + 1] == '/') || c == '#') {
      // a line comment, or a preprocessor line left after include resolution (#pragma...)
      while (i < t.size() && t[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '*') {
      i += 2;
      while (i + 1 < t.size() && !(t[i] == '*' && t[i + 1] == '/')) {
        if (t[i] == '\n') ++line;
        ++i;
      }
      i += 2;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < t.size() && (std::isalnum(static_cast<unsigned char>(t[j])) || t[j] == '_')) ++j;
      out.push_back({t.substr(i, j - i), line});
      i = j;
    } else if (c == ':' && i + 1 < t.size() && t[i + 1] == ':') {
      out.push_back({"::", line});
      i += 2;
    } else if (c == '"') {
      std::size_t j = i + 1;
      while (j < t.size() && t[j] != '"') ++j;
      out.push_back({t.substr(i, j + 1 - i), line});
      i = j + 1;
    } else {
      out.push_back({std::string(1, c), line});
      ++i;
    }
  }
  return out;
}

class Parser {
 public:
  Parser(std::vector<Tok> toks, std::vector<IdlStruct>& structs, std::map<std::string, std::int64_t>& consts)
      : t_(std::move(toks)), structs_(structs), consts_(consts) {}

  void run() {
    while (pos_ < t_.size()) definition();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const int line = pos_ < t_.size() ? t_[pos_].line : (t_.empty() ? 0 : t_.back().line);
    throw IdlError("IDL line " + std::to_string(line) + ": " + what);
  }
  const std::string& peek(std::size_t k = 0) const {
    static const std::string kEnd;
    return pos_ + k < t_.size() ? t_[pos_ + k].s : kEnd;
  }
  std::string next() {
    if (pos_ >= t_.size()) fail("unexpected end of text");
    return t_[pos_++].s;
  }
  void expect(const std::string& s) {
    if (peek() != s) fail("expected '" + s + "', found '" + peek() + "'");
    ++pos_;
  }
  std::string scoped(const std::string& n) const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s + n;
  }
  void annotations() {
    while (peek() == "@") {
      ++pos_;
      next();
      if (peek() == "(") {
        int depth = 0;
        do {
          const std::string s = next();
          if (s == "(") ++depth;
          if (s == ")") --depth;
        } while (depth > 0);
      }
    }
  }
  std::string identifier() {
    std::string s = next();
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_'))
      fail("expected a name, found '" + s + "'");
    return s;
  }
  std::string qualified_name() {
    std::string s;
    if (peek() == "::") {
      ++pos_;
    }
    s = identifier();
    while (peek() == "::") {
      ++pos_;
      s += "::" + identifier();
    }
    return s;
  }

  void definition() {
    annotations();
    const std::string kw = peek();
    if (kw == "module") {
      ++pos_;
      scope_.push_back(identifier());
      expect("{");
      while (peek() != "}") {
        if (pos_ >= t_.size()) fail("module not closed");
        definition();
      }
      expect("}");
      if (peek() == ";") ++pos_;
      scope_.pop_back();
    } else if (kw == "struct") {
      ++pos_;
      IdlStruct s;
      s.name = scoped(identifier());
      if (peek() == ";") {  // forward declaration
        ++pos_;
        return;
      }
      expect("{");
      while (peek() != "}") {
        if (pos_ >= t_.size()) fail("struct not closed");
        annotations();
        IdlField f = field_type();
        f.name = identifier();
        while (peek() == "[") {
          ++pos_;
          f.dims.push_back(static_cast<std::uint32_t>(int_value(next())));
          expect("]");
        }
        annotations();
        expect(";");
        s.fields.push_back(std::move(f));
      }
      expect("}");
      expect(";");
      structs_.push_back(std::move(s));
    } else if (kw == "const") {
      ++pos_;
      field_type();
      const std::string name = identifier();
      expect("=");
      std::string v = next();
      bool neg = false;
      if (v == "-") {
        neg = true;
        v = next();
      }
      std::int64_t value = int_value(v);
      if (neg) value = -value;
      expect(";");
      consts_[scoped(name)] = value;
      consts_[name] = value;
    } else if (kw == "typedef" || kw == "enum" || kw == "union") {
      fail("'" + kw + "' is outside the IDL subset this tool reads");
    } else {
      fail("unexpected '" + kw + "'");
    }
  }

  std::int64_t int_value(const std::string& v) {
    const auto it = consts_.find(v);
    if (it != consts_.end()) return it->second;
    try {
      std::size_t used = 0;
      const long long x = std::stoll(v, &used, 0);
      if (used != v.size() || x < 0 || x > (1ll << 31)) fail("bad integer '" + v + "'");
      return x;
    } catch (const std::logic_error&) {
      fail("bad integer '" + v + "'");
    }
  }

  IdlField field_type() {
    IdlField f;
    const std::string a = next();
    if (a == "unsigned") {
      const std::string b = next();
      if (b == "short") {
        f.type = IdlPrim::kUint16;
      } else if (b == "long") {
        if (peek() == "long") {
          ++pos_;
          f.type = IdlPrim::kUint64;
        } else {
          f.type = IdlPrim::kUint32;
        }
      } else {
        fail("bad type 'unsigned " + b + "'");
      }
    } else if (a == "long") {
      if (peek() == "long") {
        ++pos_;
        f.type = IdlPrim::kInt64;
      } else if (peek() == "double") {
        fail("long double is not supported");
      } else {
        f.type = IdlPrim::kInt32;
      }
    } else if (a == "short" || a == "int16") {
      f.type = IdlPrim::kInt16;
    } else if (a == "uint16") {
      f.type = IdlPrim::kUint16;
    } else if (a == "int32") {
      f.type = IdlPrim::kInt32;
    } else if (a == "uint32") {
      f.type = IdlPrim::kUint32;
    } else if (a == "int64") {
      f.type = IdlPrim::kInt64;
    } else if (a == "uint64") {
      f.type = IdlPrim::kUint64;
    } else if (a == "boolean") {
      f.type = IdlPrim::kBool;
    } else if (a == "octet" || a == "uint8" || a == "int8") {
      f.type = IdlPrim::kOctet;
    } else if (a == "char") {
      f.type = IdlPrim::kChar;
    } else if (a == "float") {
      f.type = IdlPrim::kFloat;
    } else if (a == "double") {
      f.type = IdlPrim::kDouble;
    } else if (a == "string" || a == "sequence" || a == "wstring" || a == "wchar" || a == "any") {
      fail("'" + a + "' is outside the fixed-size IDL subset");
    } else {
      --pos_;
      const std::string n = qualified_name();
      f.type = IdlPrim::kStruct;
      f.struct_name = resolve_struct(n);
    }
    return f;
  }

  std::string resolve_struct(const std::string& n) {
    for (std::size_t k = scope_.size() + 1; k-- > 0;) {
      std::string s;
      for (std::size_t i = 0; i < k; ++i) s += scope_[i] + "::";
      s += n;
      for (const auto& st : structs_) {
        if (st.name == s) return s;
      }
    }
    fail("unknown type '" + n + "'");
  }

  std::vector<Tok> t_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
  std::vector<IdlStruct>& structs_;
  std::map<std::string, std::int64_t>& consts_;
};

std::size_t prim_size(IdlPrim p) {
  switch (p) {
    case IdlPrim::kBool:
    case IdlPrim::kOctet:
    case IdlPrim::kChar: return 1;
    case IdlPrim::kInt16:
    case IdlPrim::kUint16: return 2;
    case IdlPrim::kInt32:
    case IdlPrim::kUint32:
    case IdlPrim::kFloat: return 4;
    case IdlPrim::kInt64:
    case IdlPrim::kUint64:
    case IdlPrim::kDouble: return 8;
    case IdlPrim::kStruct: break;
  }
  return 0;
}

class CdrReader {
 public:
  CdrReader(std::span<const std::uint8_t> payload, bool little, std::size_t max_align)
      : b_(payload), little_(little), max_align_(max_align) {}

  std::uint64_t raw(std::size_t n) {
    const std::size_t a = std::min(n, max_align_);
    pos_ = (pos_ + a - 1) / a * a;
    if (pos_ > b_.size() || b_.size() - pos_ < n) {
      throw CdrError("CDR sample too short: needs " + std::to_string(pos_ + n) + " payload bytes, has " +
                     std::to_string(b_.size()));
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t byte = b_[pos_ + i];
      v |= little_ ? byte << (8 * i) : byte << (8 * (n - 1 - i));
    }
    pos_ += n;
    return v;
  }
  std::size_t pos() const { return pos_; }
  std::size_t size() const { return b_.size(); }

 private:
  std::span<const std::uint8_t> b_;
  bool little_;
  std::size_t max_align_;
  std::size_t pos_ = 0;
};

CdrValue read_prim(CdrReader& r, IdlPrim p) {
  CdrValue v;
  const std::uint64_t x = r.raw(prim_size(p));
  v.u64 = x;
  switch (p) {
    case IdlPrim::kBool:
    case IdlPrim::kOctet:
    case IdlPrim::kChar:
    case IdlPrim::kUint16:
    case IdlPrim::kUint32:
    case IdlPrim::kUint64: v.number = static_cast<double>(x); break;
    case IdlPrim::kInt16: v.number = static_cast<std::int16_t>(x); break;
    case IdlPrim::kInt32: v.number = static_cast<std::int32_t>(x); break;
    case IdlPrim::kInt64: v.number = static_cast<double>(static_cast<std::int64_t>(x)); break;
    case IdlPrim::kFloat: {
      const auto u = static_cast<std::uint32_t>(x);
      float f;
      std::memcpy(&f, &u, 4);
      v.number = f;
      break;
    }
    case IdlPrim::kDouble: {
      double d;
      std::memcpy(&d, &x, 8);
      v.number = d;
      break;
    }
    case IdlPrim::kStruct: break;
  }
  return v;
}

void decode_struct(const IdlSchema& schema, const IdlStruct& s, const std::string& prefix, CdrReader& r, CdrSample& out,
                   int depth) {
  if (depth > 16) throw CdrError("struct nesting too deep");
  for (const auto& f : s.fields) {
    std::size_t count = 1;
    for (const auto d : f.dims) count *= d;
    const std::string base = prefix + f.name;
    if (f.type == IdlPrim::kChar && f.dims.size() == 1) {
      CdrValue v;
      v.is_text = true;
      bool ended = false;
      for (std::size_t i = 0; i < count; ++i) {
        const auto c = static_cast<char>(r.raw(1));
        if (c == '\0') ended = true;
        if (!ended) v.text += c;
      }
      out.fields.emplace_back(base, std::move(v));
      continue;
    }
    const IdlStruct* nested = nullptr;
    if (f.type == IdlPrim::kStruct) {
      nested = schema.find(f.struct_name);
      if (!nested) throw CdrError("unknown struct " + f.struct_name);
    }
    for (std::size_t i = 0; i < count; ++i) {
      std::string path = base;
      if (!f.dims.empty()) {
        std::size_t rem = i;
        std::vector<std::size_t> idx(f.dims.size());
        for (std::size_t k = f.dims.size(); k-- > 0;) {
          idx[k] = rem % f.dims[k];
          rem /= f.dims[k];
        }
        for (const auto k : idx) path += "[" + std::to_string(k) + "]";
      }
      if (nested) {
        decode_struct(schema, *nested, path + ".", r, out, depth + 1);
      } else {
        out.fields.emplace_back(path, read_prim(r, f.type));
      }
    }
  }
}

}  // namespace

std::string resolve_idl_includes(const std::string& root, const IdlLoader& load) {
  std::set<std::string> done;
  std::vector<std::string> stack;
  std::string out;
  resolve(root, load, done, stack, out);
  return out;
}

std::string idl_file_for_type(const std::string& type_name) {
  const std::size_t p = type_name.rfind("::");
  const std::string n = p == std::string::npos ? type_name : type_name.substr(p + 2);
  std::string out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto c = static_cast<unsigned char>(n[i]);
    if (std::isupper(c)) {
      if (i > 0) out += '_';
      out += static_cast<char>(std::tolower(c));
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + ".idl";
}

IdlSchema IdlSchema::parse(const std::string& text) {
  IdlSchema s;
  Parser(tokenize(text), s.structs_, s.constants_).run();
  return s;
}

const IdlStruct* IdlSchema::find(const std::string& name) const {
  for (const auto& s : structs_) {
    if (s.name == name) return &s;
  }
  const IdlStruct* found = nullptr;
  for (const auto& s : structs_) {
    const std::size_t p = s.name.rfind("::");
    if ((p == std::string::npos ? s.name : s.name.substr(p + 2)) == name) {
      if (found) return nullptr;
      found = &s;
    }
  }
  return found;
}

const CdrValue* CdrSample::get(const std::string& path) const {
  for (const auto& [k, v] : fields) {
    if (k == path) return &v;
  }
  return nullptr;
}

double CdrSample::number(const std::string& path) const {
  const CdrValue* v = get(path);
  if (!v) throw CdrError("no field '" + path + "' in the sample");
  return v->number;
}

CdrSample decode_cdr(const IdlSchema& schema, const std::string& type, std::span<const std::uint8_t> bytes) {
  const IdlStruct* s = schema.find(type);
  if (!s) throw CdrError("type " + type + " not in the schema");
  if (bytes.size() < 4) throw CdrError("CDR sample shorter than its encapsulation header");
  const std::uint16_t rep = static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
  bool little = false;
  std::size_t align = 8;
  switch (rep) {
    case 0x0000: little = false; break;  // CDR_BE
    case 0x0001: little = true; break;   // CDR_LE
    case 0x0006:
      little = false;
      align = 4;
      break;  // PLAIN_CDR2_BE
    case 0x0007:
      little = true;
      align = 4;
      break;  // PLAIN_CDR2_LE
    default:
      throw CdrError("unsupported CDR encapsulation 0x" + [&] {
        char b[8];
        std::snprintf(b, sizeof b, "%04x", rep);
        return std::string(b);
      }());
  }
  const std::size_t padding = bytes[3] & 0x03u;  // options: number of padding bytes at the end
  CdrReader r(bytes.subspan(4), little, align);
  CdrSample out;
  decode_struct(schema, *s, "", r, out, 0);
  const std::size_t left = r.size() - r.pos();
  if (left > std::max<std::size_t>(padding, 7)) {
    throw CdrError("CDR sample has " + std::to_string(left) + " bytes more than " + type + " holds");
  }
  return out;
}

}  // namespace antiswing::recording
