// One typed schema per config section: every key with its member, type, range, unit, doc
// and whether a change needs a restart. The schema is the only place a key is described:
// the parser (Section::parse), the restart list (Section::restart_paths) and the reference
// file config/twinsight.yaml (Section::write) all come from it.
//
// A key's default is its member's value in a default-constructed struct, so each default
// lives once, in the struct's initializer. Parsing reads through config::Map, so every
// error keeps its form ("file: path.key: got 'value', expected ...") and unknown keys are
// rejected by Map::finish().
//
// Schemas are built once (function-local statics) and read only afterwards; a built
// Section is thread-compatible and its const methods may be called from any thread.
#pragma once
#include <concepts>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "twinsight/config/reader.hpp"

namespace twinsight::config {

/// When a changed value takes effect on a reload (SIGHUP).
enum class Restart : std::uint8_t {
  kLive,     ///< From the next frame.
  kRestart,  ///< Only at start-up; a reload reports "needs restart" and keeps the running value.
};

/// One string <-> enum table, in the order the error message lists the choices.
template <typename E>
using Choices = std::vector<std::pair<std::string, E>>;

/// The name of `value` in `table`; "" when absent.
template <typename E>
std::string choice_name(const Choices<E>& table, E value) {
  for (const auto& [name, v] : table) {
    if (v == value) return name;
  }
  return {};
}

// ---- value text of the reference file (each reads back to the same value) ----
std::string format_value(double v);  ///< Shortest text that reads back to exactly v.
std::string format_value(float v);
std::string format_value(int v);
std::string format_value(bool v);
std::string format_value(const std::string& v);  ///< Quoted where YAML would read it otherwise.
std::string format_value(const std::vector<double>& v);  ///< Flow sequence "[a, b]".
/// Reads a string restricted to `allowed`; fails with "one of: a, b" (Map::read_choice).
void read_choice(const Map& m, const std::string& key, std::string& out,
                 const std::vector<std::string>& allowed);
/// Range text as in the parser's messages: "[min, max]".
std::string range_text(double min, double max);
std::string range_text(int min, int max);

/// Lines of a YAML document being written: "key: value  # comment", indented two spaces per
/// depth, comments aligned at column kCommentColumn.
class Writer {
 public:
  static constexpr std::size_t kCommentColumn = 30;
  /// "key: value" (value may be empty for a mapping that follows) with its comment.
  void entry(int depth, const std::string& key, const std::string& value,
             const std::string& comment);
  /// A whole comment line ("# text") at `depth`.
  void comment(int depth, const std::string& text);
  /// "- item" (a flow mapping) under a list key.
  void item(int depth, const std::string& flow);
  void blank();
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string text_;
};

/// Joins the comment parts of one key: "[restart] doc, unit, range".
std::string describe(Restart restart, const std::string& doc, const std::string& unit,
                     const std::string& range);

/// A `key: value` flow mapping of one list item: "{id: 1, address: 127.0.0.1}".
std::string flow_mapping(const std::vector<std::pair<std::string, std::string>>& kv);

/// The schema of one section: a list of keys (and checks) in file order.
template <typename T>
class Section {
 public:
  /// One entry: a key, or (key empty) a check run between the reads, in order.
  struct Entry {
    std::string key;
    Restart restart = Restart::kLive;
    std::function<void(const Map&, T&)> read;
    /// Writes the key's line(s) at `depth` (absent for checks and notes).
    std::function<void(const T&, Writer&, int)> write;
    /// Adds the restart-only paths under `path` (nested sections).
    std::function<void(const std::string&, std::vector<std::string>&)> restart_paths;
    /// A flat scalar: its value text and range (for the reference file and tests).
    std::function<std::string(const T&)> value;
    std::string range;
  };

  /// A number in [min, max] (int, float or double, as the member).
  template <typename M>
    requires(std::same_as<M, int> || std::same_as<M, float> || std::same_as<M, double>)
  Section& number(const std::string& key, M T::*member, M min, M max, const std::string& unit,
                  const std::string& doc, Restart restart = Restart::kLive) {
    return scalar<M>(
        key, [member](T& c) -> M& { return c.*member; }, range_text(min, max), unit, doc,
        restart, [key, min, max](const Map& m, M& out) { m.read(key, out, min, max); });
  }
  /// A number reached through `get` (members of nested structs kept flat in the file).
  template <typename M, typename Get>
  Section& number_at(const std::string& key, Get get, M min, M max, const std::string& unit,
                     const std::string& doc, Restart restart = Restart::kLive) {
    return scalar<M>(
        key, std::function<M&(T&)>(get), range_text(min, max), unit, doc, restart,
        [key, min, max](const Map& m, M& out) { m.read(key, out, min, max); });
  }
  Section& flag(const std::string& key, bool T::*member, const std::string& doc,
                Restart restart = Restart::kLive) {
    return scalar<bool>(
        key, [member](T& c) -> bool& { return c.*member; }, "", "", doc, restart,
        [key](const Map& m, bool& out) { m.read(key, out); });
  }
  Section& text(const std::string& key, std::string T::*member, const std::string& doc,
                Restart restart = Restart::kLive) {
    return scalar<std::string>(
        key, [member](T& c) -> std::string& { return c.*member; }, "", "", doc, restart,
        [key](const Map& m, std::string& out) { m.read(key, out); });
  }
  /// A string restricted to `allowed` (listed in this order in the message and the file).
  Section& text_choice(const std::string& key, std::string T::*member,
                       std::vector<std::string> allowed, const std::string& doc,
                       Restart restart = Restart::kLive) {
    const std::string range = join_choices(allowed);
    return scalar<std::string>(
        key, [member](T& c) -> std::string& { return c.*member; }, range, "", doc, restart,
        [key, allowed](const Map& m, std::string& out) { read_choice(m, key, out, allowed); });
  }
  /// An enum read by its names in `table`.
  template <typename E>
  Section& choice(const std::string& key, E T::*member, Choices<E> table, const std::string& doc,
                  Restart restart = Restart::kLive) {
    std::vector<std::string> names;
    for (const auto& [name, v] : table) names.push_back(name);
    Entry e;
    e.key = key;
    e.restart = restart;
    e.range = join_choices(names);
    e.read = [key, member, table, names](const Map& m, T& c) {
      std::string name = choice_name(table, c.*member);
      read_choice(m, key, name, names);
      for (const auto& [n, v] : table) {
        if (n == name) c.*member = v;
      }
    };
    e.value = [member, table](const T& c) { return choice_name(table, c.*member); };
    add_line(e, "", doc);
    return *this;
  }
  /// A sequence of numbers in [min, max]; `size` 0 = any length.
  Section& numbers(const std::string& key, std::vector<double> T::*member, std::size_t size,
                   double min, double max, const std::string& unit, const std::string& doc,
                   Restart restart = Restart::kLive) {
    return scalar<std::vector<double>>(
        key, [member](T& c) -> std::vector<double>& { return c.*member; }, range_text(min, max),
        unit, doc, restart, [key, size, min, max](const Map& m, std::vector<double>& out) {
          m.read(key, out, size, min, max);
        });
  }
  /// A key whose reading is irregular (alternative keys, derived members): `read` reads it,
  /// `value` gives its text in the file.
  Section& custom(const std::string& key, std::function<void(const Map&, T&)> read,
                  std::function<std::string(const T&)> value, const std::string& range,
                  const std::string& unit, const std::string& doc,
                  Restart restart = Restart::kLive) {
    Entry e;
    e.key = key;
    e.restart = restart;
    e.range = range;
    e.read = std::move(read);
    e.value = std::move(value);
    add_line(e, unit, doc);
    return *this;
  }
  /// A nested mapping with its own schema.
  template <typename U>
  Section& section(const std::string& key, U T::*member, const Section<U>& sub,
                   const std::string& doc, Restart restart = Restart::kLive) {
    Entry e;
    e.key = key;
    e.restart = restart;
    const Section<U>* s = &sub;
    e.read = [key, member, s](const Map& m, T& c) { s->read_into(m.map(key), c.*member); };
    e.write = [key, member, s, restart, doc](const T& c, Writer& w, int depth) {
      w.entry(depth, key, "", describe(restart, doc, "", ""));
      s->write(c.*member, w, depth + 1);
    };
    e.restart_paths = [key, s, restart](const std::string& path, std::vector<std::string>& out) {
      const std::string p = path.empty() ? key : path + "." + key;
      if (restart == Restart::kRestart) {
        out.push_back(p);
      } else {
        s->restart_paths(p, out);
      }
    };
    entries_.push_back(std::move(e));
    return *this;
  }
  /// A sequence of mappings, each read with `item` (present: replaces the default list).
  template <typename U>
  Section& list(const std::string& key, std::vector<U> T::*member, const Section<U>& item,
                const std::string& doc, Restart restart = Restart::kLive) {
    Entry e;
    e.key = key;
    e.restart = restart;
    const Section<U>* s = &item;
    e.read = [key, member, s](const Map& m, T& c) {
      if (!m.has(key)) {
        (void)m.list(key);  // marks the key read (a null value)
        return;
      }
      std::vector<U> out;
      for (const Map& one : m.list(key)) out.push_back(s->parse(one));
      c.*member = std::move(out);
    };
    e.write = [key, member, s, restart, doc](const T& c, Writer& w, int depth) {
      w.entry(depth, key, (c.*member).empty() ? "[]" : "", describe(restart, doc, "", ""));
      for (const U& one : c.*member) w.item(depth + 1, s->flow(one));
    };
    e.restart_paths = [key, restart](const std::string& path, std::vector<std::string>& out) {
      if (restart == Restart::kRestart) out.push_back(path.empty() ? key : path + "." + key);
    };
    entries_.push_back(std::move(e));
    return *this;
  }
  /// A check (or derivation) run after the reads declared before it; it calls m.fail().
  Section& check(std::function<void(const Map&, T&)> fn) {
    Entry e;
    e.read = std::move(fn);
    entries_.push_back(std::move(e));
    return *this;
  }
  /// A comment line of the reference file at this place.
  Section& note(const std::string& text) {
    Entry e;
    e.write = [text](const T&, Writer& w, int depth) { w.comment(depth, text); };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// A default-constructed T with every key of `m` read over it; throws ConfigError.
  [[nodiscard]] T parse(const Map& m) const {
    T c{};
    read_into(m, c);
    return c;
  }
  /// Reads every key of `m` over `c` (absent keys keep c's values), then m.finish().
  void read_into(const Map& m, T& c) const {
    for (const Entry& e : entries_) {
      if (e.read) e.read(m, c);
    }
    m.finish();
  }
  /// The lines of `c` at `depth`, in schema order.
  void write(const T& c, Writer& w, int depth) const {
    for (const Entry& e : entries_) {
      if (e.write) e.write(c, w, depth);
    }
  }
  /// `c` as one flow mapping of its flat keys (list items).
  [[nodiscard]] std::string flow(const T& c) const {
    std::vector<std::pair<std::string, std::string>> kv;
    for (const Entry& e : entries_) {
      if (e.value) kv.emplace_back(e.key, e.value(c));
    }
    return flow_mapping(kv);
  }
  /// Dotted paths (under `path`) of the keys and sections marked Restart::kRestart.
  void restart_paths(const std::string& path, std::vector<std::string>& out) const {
    for (const Entry& e : entries_) {
      if (e.restart_paths) {
        e.restart_paths(path, out);
      } else if (!e.key.empty() && e.restart == Restart::kRestart) {
        out.push_back(path.empty() ? e.key : path + "." + e.key);
      }
    }
  }
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }

 private:
  static std::string join_choices(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : " | ") + n;
    return s;
  }
  template <typename M, typename Read>
  Section& scalar(const std::string& key, std::function<M&(T&)> get, const std::string& range,
                  const std::string& unit, const std::string& doc, Restart restart, Read read) {
    Entry e;
    e.key = key;
    e.restart = restart;
    e.range = range;
    e.read = [get, read](const Map& m, T& c) { read(m, get(c)); };
    // The write side only reads the member; get() takes a T& to serve both sides.
    e.value = [get](const T& c) { return format_value(get(const_cast<T&>(c))); };
    add_line(e, unit, doc);
    return *this;
  }
  void add_line(Entry& e, const std::string& unit, const std::string& doc) {
    e.write = [key = e.key, value = e.value, comment = describe(e.restart, doc, unit, e.range)](
                  const T& c, Writer& w, int depth) { w.entry(depth, key, value(c), comment); };
    entries_.push_back(std::move(e));
  }

  std::vector<Entry> entries_;
};

}  // namespace twinsight::config
