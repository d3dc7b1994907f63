#include "json_writer.hpp"

#include <cmath>
#include <stdexcept>

namespace nanoplan::io {

void JsonWriter::indent(size_t depth) {
  out_.append(depth, ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {  // the key wrote the separator already
    after_key_ = false;
    return;
  }
  if (levels_.empty()) return;
  Level& level = levels_.back();
  if (level.is_object) throw std::logic_error("JsonWriter: a value in an object needs a key");
  out_ += level.empty ? "\n" : ",\n";
  level.empty = false;
  indent(levels_.size());
}

void JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  levels_.push_back(Level{true, true, {}});
}

void JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  levels_.push_back(Level{false, true, {}});
}

void JsonWriter::close(char bracket) {
  if (levels_.empty() || levels_.back().is_object != (bracket == '}') || after_key_)
    throw std::logic_error("JsonWriter: unbalanced close");
  const bool empty = levels_.back().empty;
  levels_.pop_back();
  if (!empty) {
    out_ += '\n';
    indent(levels_.size());
  }
  out_ += bracket;
}

void JsonWriter::end_object() {
  close('}');
}
void JsonWriter::end_array() {
  close(']');
}

void JsonWriter::key(std::string_view name) {
  if (levels_.empty() || !levels_.back().is_object || after_key_)
    throw std::logic_error("JsonWriter: a key outside an object");
  Level& level = levels_.back();
  if (!level.empty && !(level.last_key < name))
    throw std::logic_error("JsonWriter: key \"" + std::string(name) + "\" out of order");
  out_ += level.empty ? "\n" : ",\n";
  level.empty = false;
  level.last_key.assign(name);
  indent(levels_.size());
  write_string(name);
  out_ += ": ";
  after_key_ = true;
}

void JsonWriter::value(std::string_view text) {
  before_value();
  write_string(text);
}

void JsonWriter::write_string(std::string_view text) {
  bool plain = true;  // printable ASCII without quote or backslash is written as it is
  for (const char c : text) plain = plain && c >= 0x20 && c < 0x7F && c != '"' && c != '\\';
  if (plain) {
    out_ += '"';
    out_.append(text);
    out_ += '"';
  } else {  // escapes and UTF-8 checks exactly as nlohmann's (it throws on invalid UTF-8)
    out_ += nlohmann::json(std::string(text)).dump();
  }
}

void JsonWriter::value(double number) {
  before_value();
  if (!std::isfinite(number)) {
    out_ += "null";
    return;
  }
  char buffer[64];
  const char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, number);
  out_.append(buffer, static_cast<size_t>(end - buffer));
}

void JsonWriter::value(long long number) {
  before_value();
  out_ += std::to_string(number);
}

void JsonWriter::value(bool flag) {
  before_value();
  out_ += flag ? "true" : "false";
}

void JsonWriter::null() {
  before_value();
  out_ += "null";
}

void JsonWriter::value(const nlohmann::json& doc) {
  switch (doc.type()) {
    case nlohmann::json::value_t::object:
      begin_object();
      for (auto it = doc.begin(); it != doc.end(); ++it) {
        key(it.key());
        value(it.value());
      }
      end_object();
      return;
    case nlohmann::json::value_t::array:
      begin_array();
      for (const auto& element : doc) value(element);
      end_array();
      return;
    case nlohmann::json::value_t::string:
      value(std::string_view(doc.get_ref<const std::string&>()));
      return;
    case nlohmann::json::value_t::number_float:
      value(doc.get<double>());
      return;
    case nlohmann::json::value_t::boolean:
      value(doc.get<bool>());
      return;
    case nlohmann::json::value_t::null:
      null();
      return;
    default:  // integers, unsigned ones included, and anything else: as nlohmann writes it
      before_value();
      out_ += doc.dump();
      return;
  }
}

void JsonWriter::point(double x, double y) {
  begin_array();
  value(x);
  value(y);
  end_array();
}

std::string JsonWriter::finish() {
  if (!levels_.empty() || after_key_) throw std::logic_error("JsonWriter: unclosed value");
  out_ += '\n';
  return std::move(out_);
}

}  // namespace nanoplan::io
