#pragma once
/// The project's OMG IDL as MCAP / Foxglove schema text, and a CDR decoder driven by it.
///
/// - resolve_idl_includes: a root .idl file with its `#include "x.idl"` / `#include <x.idl>`
///   inlined (each file once, in dependency order; cycles and missing files are errors), the
///   form MCAP's `omgidl` schema encoding and Foxglove expect (one self-contained text).
/// - IdlSchema: the subset of IDL the project uses (modules, `const`, `@final` structs of
///   primitive fields, nested structs, fixed arrays incl. `char name[N]`), fully qualified
///   names (`antiswing::msg::VehicleState`).
/// - decode_cdr: the CDR bytes of one sample (4-byte encapsulation header: XCDR1 CDR_LE/BE,
///   or XCDR2 PLAIN_CDR2 LE/BE; final structs need no DHEADER) -> flat fields `q[3]`, `reason`.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace antiswing::recording {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads an IDL file by the name used in an #include (or the root name); nullopt if absent.
using IdlLoader = std::function<std::optional<std::string>(const std::string& name)>;

/// `root` with every include inlined (depth-first, each file once). Throws IdlError naming
/// the file for a missing include or an include cycle.
std::string resolve_idl_includes(const std::string& root, const IdlLoader& load);

/// The IDL file name of a project type: "antiswing::msg::VehicleState" -> "vehicle_state.idl".
std::string idl_file_for_type(const std::string& type_name);

enum class IdlPrim {
  kBool,
  kOctet,
  kChar,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat,
  kDouble,
  kStruct
};

struct IdlField {
  std::string name;
  IdlPrim type = IdlPrim::kDouble;
  std::string struct_name;          // fully qualified, when type == kStruct
  std::vector<std::uint32_t> dims;  // fixed array dimensions, outermost first
};

struct IdlStruct {
  std::string name;  // fully qualified
  std::vector<IdlField> fields;
};

class IdlSchema {
 public:
  /// Parses resolved IDL text. Throws IdlError with the line for anything outside the subset.
  static IdlSchema parse(const std::string& text);
  /// The struct named `name` (fully qualified, or unqualified if unique), or nullptr.
  const IdlStruct* find(const std::string& name) const;
  /// Integer constants (fully qualified and short names): "antiswing::msg::SAFETY_KILL" -> 3.
  const std::map<std::string, std::int64_t>& constants() const { return constants_; }
  const std::vector<IdlStruct>& structs() const { return structs_; }

 private:
  std::vector<IdlStruct> structs_;
  std::map<std::string, std::int64_t> constants_;
};

/// One decoded leaf: numbers as double (integers exactly up to 2^53; 64-bit values also in
/// `u64`), char arrays as text.
struct CdrValue {
  double number = 0.0;
  std::uint64_t u64 = 0;
  std::string text;
  bool is_text = false;
};

/// Decoded sample: leaf path ("q[3]", "pose.p[0]", "reason") -> value, in field order.
struct CdrSample {
  std::vector<std::pair<std::string, CdrValue>> fields;
  /// The value at `path`, or nullptr.
  const CdrValue* get(const std::string& path) const;
  /// Number at `path`; throws CdrError if absent.
  double number(const std::string& path) const;
};

/// Decodes `bytes` (encapsulation header + payload) as struct `type` of `schema`. Throws
/// CdrError for a short buffer, an unknown encapsulation or bytes left over past alignment
/// padding (a sample of another type).
CdrSample decode_cdr(const IdlSchema& schema, const std::string& type, std::span<const std::uint8_t> bytes);

}  // namespace antiswing::recording
