#pragma once
// Writes JSON text as it is produced, in exactly the layout of nlohmann's `dump(1)` (the layout
// plans and scenes have always had: one-space indents, keys in byte order, doubles in their
// shortest round-trip form), without building a document first: a plan of a million steps made
// some ten million document nodes only to print them. Private to the io module.

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace nanoplan::io {

/// A streaming writer. Keys of one object must come in byte order (as a document keeps them);
/// a key out of order is a programming error and throws std::logic_error.
class JsonWriter {
 public:
  /// Opens an object (as a value, or as the value of the last key).
  void begin_object();
  /// Closes the innermost object.
  void end_object();
  /// Opens an array.
  void begin_array();
  /// Closes the innermost array.
  void end_array();
  /// Names the next value of the innermost object.
  void key(std::string_view name);
  /// A string value.
  void value(std::string_view text);
  /// A string value.
  void value(const std::string& text) { value(std::string_view(text)); }
  /// A string value (not a boolean: a literal is a string).
  void value(const char* text) { value(std::string_view(text)); }
  /// A double, shortest round-trip; `null` when not finite (as nlohmann writes it).
  void value(double number);
  /// An integer.
  void value(long long number);
  /// A boolean.
  void value(bool flag);
  /// `null`.
  void null();
  /// Any document, written in the same layout at the current depth.
  void value(const nlohmann::json& doc);
  /// key(name), then the value.
  template <class T>
  void field(std::string_view name, const T& v) {
    key(name);
    value(v);
  }
  /// A point as [x, y].
  void point(double x, double y);
  /// The text written, with the final newline; the writer is left empty.
  std::string finish();

 private:
  struct Level {
    bool is_object;
    bool empty = true;
    std::string last_key;
  };
  void before_value();  // the separator and indent an element needs
  void indent(size_t depth);
  void write_string(std::string_view text);  // quoted and escaped
  void close(char bracket);
  std::string out_;
  std::vector<Level> levels_;
  bool after_key_ = false;
};

}  // namespace nanoplan::io
