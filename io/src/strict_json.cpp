#include "strict_json.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace nanoplan::io {
namespace {

using json = nlohmann::json;
constexpr int kMaxDepth = 64;

// Tracks where the parser is so that a duplicate key can be reported with its JSON path.
struct Frame {
  bool is_array = false;
  long index = -1;
  std::string key;
  std::vector<std::string> keys;         // the object's keys so far (few: searched, not hashed)
  std::unordered_set<std::string> many;  // all of them, once there are more than a few
  // True when `k` is new to this object (and remembers it).
  bool add_key(const std::string& k) {
    constexpr std::size_t kFew = 16;
    if (many.empty() && keys.size() < kFew) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) return false;
      keys.push_back(k);
      return true;
    }
    if (many.empty()) many.insert(keys.begin(), keys.end());
    return many.insert(k).second;
  }
};

std::string frames_path(const std::vector<Frame>& frames) {
  std::string p;
  for (size_t i = 1; i < frames.size(); ++i) {  // frame 0 is the root, it has no name
    const Frame& parent = frames[i - 1];
    if (parent.is_array)
      p += "[" + std::to_string(parent.index) + "]";
    else
      p += (p.empty() ? "" : ".") + parent.key;
  }
  return p;
}

// Thrown when a captured array turns out not to be plain: the text is read again into a document.
struct NotPlain {};

// Reads the elements of one `objects` or `destinations` array from SAX events while they keep the
// plain shape. It checks only what makes an element plain; everything it lets through is what the
// scene reader would accept field by field, so the records are what it would have built.
class PlacedCapture {
 public:
  explicit PlacedCapture(double max_magnitude) : max_magnitude_(max_magnitude) {}

  bool active() const { return target_ != nullptr || dtarget_ != nullptr; }
  void begin(std::vector<Object>& out) { target_ = &out, state_ = State::Array; }
  void begin(std::vector<Destination>& out) { dtarget_ = &out, state_ = State::Array; }

  void on_string(const std::string& s) {
    if (state_ != State::Value || (field_ != Field::Id && field_ != Field::Type)) throw NotPlain{};
    (field_ == Field::Id ? item_.id : item_.type) = s;
    state_ = State::Item;
  }
  void on_number(double v, bool integer, long long as_integer) {
    if (state_ == State::Value && field_ == Field::Priority) {
      if (!integer || as_integer < -1000000000LL || as_integer > 1000000000LL) throw NotPlain{};
      item_.priority = static_cast<long>(as_integer);
      state_ = State::Item;
      return;
    }
    if (state_ != State::X && state_ != State::Y) throw NotPlain{};
    if (!std::isfinite(v) || std::fabs(v) > max_magnitude_) throw NotPlain{};
    (state_ == State::X ? item_.at.x : item_.at.y) = v == 0 ? 0.0 : v;  // -0 is 0
    state_ = state_ == State::X ? State::Y : State::End;
  }
  void on_key(const std::string& k) {
    if (state_ != State::Item) throw NotPlain{};
    field_ = k == "id"                       ? Field::Id
             : k == "at"                     ? Field::At
             : k == "type"                   ? Field::Type
             : (k == "priority" && dtarget_) ? Field::Priority
                                             : Field::None;
    const unsigned bit = 1u << static_cast<unsigned>(field_);
    if (field_ == Field::None || (seen_ & bit)) throw NotPlain{};  // unknown, "extra" or repeated
    seen_ |= bit;
    state_ = State::Value;
  }
  void on_start_object() {
    if (state_ != State::Array) throw NotPlain{};
    item_ = Destination{}, seen_ = 0, state_ = State::Item;
  }
  void on_end_object() {
    const unsigned needed =
        (1u << static_cast<unsigned>(Field::Id)) | (1u << static_cast<unsigned>(Field::At));
    if (state_ != State::Item || (seen_ & needed) != needed) throw NotPlain{};
    if (target_)
      target_->push_back(Object{std::move(item_.id), item_.at, std::move(item_.type)});
    else
      dtarget_->push_back(std::move(item_));
    state_ = State::Array;
  }
  void on_start_array() {
    if (state_ != State::Value || field_ != Field::At) throw NotPlain{};
    state_ = State::X;
  }
  // True when the captured array itself ends.
  bool on_end_array() {
    if (state_ == State::End) {  // the end of `at`
      state_ = State::Item;
      return false;
    }
    if (state_ != State::Array) throw NotPlain{};
    target_ = nullptr, dtarget_ = nullptr;
    return true;
  }

 private:
  enum class State { Array, Item, Value, X, Y, End };
  enum class Field : unsigned { Id, At, Type, Priority, None };
  double max_magnitude_;
  std::vector<Object>* target_ = nullptr;
  std::vector<Destination>* dtarget_ = nullptr;
  State state_ = State::Array;
  Field field_ = Field::None;
  unsigned seen_ = 0;
  Destination item_;  // an object's fields are a destination's without the priority
};

// One SAX pass over the text that builds the document (through nlohmann's own DOM builder, as
// json::parse does) and checks what nlohmann lets through: duplicate keys (it keeps the last; the
// contract calls them bad input), each checked against its object's earlier keys with the JSON
// path at hand for the message; also the nesting depth and numbers a double cannot hold. Linear,
// where nlohmann's parser callback rescans the parent at every value, and one lexing of the text
// instead of a checking pass and a parse (a million objects: 0.5 s less).
class StrictSax {
 public:
  StrictSax(const std::string& file, StrictDocument& out, bool capture_placed, double max_magnitude)
      : file_(file),
        out_(out),
        capture_placed_(capture_placed),
        capture_(max_magnitude),
        dom_(out.doc) {}

  bool null() { return plain() && value() && dom_.null(); }
  bool boolean(bool b) { return plain() && value() && dom_.boolean(b); }
  bool number_integer(json::number_integer_t n) {
    if (capture_.active()) return capture_.on_number(static_cast<double>(n), true, n), true;
    return value() && dom_.number_integer(n);
  }
  bool number_unsigned(json::number_unsigned_t n) {
    if (capture_.active()) {
      const bool small = n <= 1000000000ULL;  // a priority beyond fails as a priority anyway
      return capture_.on_number(static_cast<double>(n), small,
                                small ? static_cast<long long>(n) : 0),
             true;
    }
    return value() && dom_.number_unsigned(n);
  }
  bool number_float(json::number_float_t x, const std::string& s) {
    if (capture_.active()) return capture_.on_number(x, false, 0), true;
    return value() && dom_.number_float(x, s);
  }
  bool string(std::string& s) {
    if (capture_.active()) return capture_.on_string(s), true;
    return value() && dom_.string(s);
  }
  bool binary(json::binary_t& b) { return plain() && value() && dom_.binary(b); }
  bool start_object(std::size_t n) {
    if (capture_.active()) return capture_.on_start_object(), true;
    return open(false) && dom_.start_object(n);
  }
  bool start_array(std::size_t n) {
    if (capture_.active()) return capture_.on_start_array(), true;
    if (capture_placed_ && frames_.size() == 1 && !frames_[0].is_array) {
      const std::string& k = frames_[0].key;
      if (k == "objects") return capture_.begin(out_.objects.emplace()), dom_.start_array(0);
      if (k == "destinations")
        return capture_.begin(out_.destinations.emplace()), dom_.start_array(0);
    }
    return open(true) && dom_.start_array(n);
  }
  bool end_object() {
    if (capture_.active()) return capture_.on_end_object(), true;
    return close() && dom_.end_object();
  }
  bool end_array() {
    if (capture_.active()) return !capture_.on_end_array() || dom_.end_array();
    return close() && dom_.end_array();
  }
  bool key(std::string& k) {
    if (capture_.active()) return capture_.on_key(k), true;
    Frame& f = frames_.back();
    if (!f.add_key(k)) {
      const std::string where = frames_path(frames_);
      throw InputError(file_, where.empty() ? k : where + "." + k, "duplicate key \"" + k + "\"");
    }
    f.key = k;
    return dom_.key(k);
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    plain();            // inside a captured array the path below is not known: read the text again
    if (e.id == 406) {  // a number JSON cannot hold as a double (1e400): name the value read
      std::string where = frames_path(frames_);
      if (!frames_.empty() && frames_.back().is_array)
        where += "[" + std::to_string(frames_.back().index + 1) + "]";
      else if (!frames_.empty())
        where += (where.empty() ? "" : ".") + frames_.back().key;
      throw InputError(file_, where, "number out of range");
    }
    std::string what = e.what();
    const auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    throw InputError(file_, "", "malformed JSON: " + what);
  }

 private:
  // A value a captured array cannot hold gives the capture up.
  bool plain() const {
    if (capture_.active()) throw NotPlain{};
    return true;
  }
  bool value() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
    return true;
  }
  bool open(bool is_array) {
    value();
    if (static_cast<int>(frames_.size()) >= kMaxDepth)
      throw InputError(file_, frames_path(frames_),
                       "nesting deeper than " + std::to_string(kMaxDepth));
    frames_.push_back(Frame{is_array, -1, {}, {}, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  const std::string& file_;
  StrictDocument& out_;
  bool capture_placed_;
  PlacedCapture capture_;
  std::vector<Frame> frames_;
  nlohmann::detail::json_sax_dom_parser<json> dom_;
};

StrictDocument parse_once(const std::string& text, const std::string& file, bool capture_placed,
                          double max_magnitude) {
  StrictDocument out;
  StrictSax reader(file, out, capture_placed, max_magnitude);
  json::sax_parse(text, &reader, nlohmann::detail::input_format_t::json, /*strict=*/true,
                  /*ignore_comments=*/false);
  return out;
}

}  // namespace

StrictDocument parse_strict(const std::string& text, const std::string& file, bool capture_placed,
                            double max_magnitude) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    throw InputError(file, "", "starts with a UTF-8 byte order mark; save the file without it");
  if (capture_placed) {
    try {
      return parse_once(text, file, true, max_magnitude);
    } catch (const NotPlain&) {  // some element is not plain: the document's reader names it
    }
  }
  return parse_once(text, file, false, max_magnitude);
}

}  // namespace nanoplan::io
