#include "twinsight/config/schema.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace twinsight::config {
namespace {

enum class Colour : std::uint8_t { kRed, kGreen };

struct Inner {
  int count = 4;
  bool on = true;
};

struct Item {
  int id = 0;
  std::string name;
};

struct Demo {
  double gain = 0.25;
  float scale = 1.5F;
  int frames = 10;
  std::string path = "data/x";
  std::string level = "info";
  Colour colour = Colour::kGreen;
  std::vector<double> xyz{1.0, 2.0, 3.0};
  Inner inner;
  std::vector<Item> items{{1, "a"}};
};

const Section<Inner>& inner_schema() {
  static const auto s = Section<Inner>()
                            .number("count", &Inner::count, 1, 8, "", "how many")
                            .flag("on", &Inner::on, "switch");
  return s;
}

const Section<Item>& item_schema() {
  static const auto s = Section<Item>()
                            .number("id", &Item::id, 0, 99, "", "")
                            .text("name", &Item::name, "")
                            .check([](const Map& m, Item& i) {
                              if (i.name.empty()) m.fail("name", "a name");
                            });
  return s;
}

const Section<Demo>& demo_schema() {
  static const auto s =
      Section<Demo>()
          .note("a demo section")
          .number("gain", &Demo::gain, 0.0, 1.0, "m", "a gain")
          .number("scale", &Demo::scale, 0.5F, 4.0F, "", "a scale")
          .number("frames", &Demo::frames, 1, 100, "frames", "a count", Restart::kRestart)
          .text("path", &Demo::path, "a path", Restart::kRestart)
          .text_choice("level", &Demo::level, {"info", "debug"}, "")
          .choice("colour", &Demo::colour, Choices<Colour>{{"red", Colour::kRed},
                                                           {"green", Colour::kGreen}},
                  "a colour")
          .numbers("xyz", &Demo::xyz, 3, -5.0, 5.0, "m", "a point")
          .section("inner", &Demo::inner, inner_schema(), "nested", Restart::kRestart)
          .list("items", &Demo::items, item_schema(), "items")
          .check([](const Map& m, Demo& d) {
            if (d.gain > 0.5 && d.frames > 50) m.fail("frames", "at most 50 when gain > 0.5");
          });
  return s;
}

Demo parse(const std::string& yaml) {
  return demo_schema().parse(Map::load_string(yaml, "demo.yaml").map("demo"));
}

std::string error_of(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Schema, AbsentKeysKeepTheStructDefaults) {
  const Demo d = parse("demo: {}");
  EXPECT_EQ(d.gain, 0.25);
  EXPECT_EQ(d.frames, 10);
  EXPECT_EQ(d.colour, Colour::kGreen);
  EXPECT_EQ(d.inner.count, 4);
  ASSERT_EQ(d.items.size(), 1U);
  EXPECT_EQ(d.items[0].name, "a");
}

TEST(Schema, ReadsEveryKind) {
  const Demo d = parse(
      "demo: {gain: 0.5, scale: 2, frames: 7, path: p, level: debug, colour: red, "
      "xyz: [0, 0, 1], inner: {count: 2, on: false}, items: [{id: 5, name: b}, {id: 6, name: c}]}");
  EXPECT_EQ(d.gain, 0.5);
  EXPECT_EQ(d.scale, 2.0F);
  EXPECT_EQ(d.frames, 7);
  EXPECT_EQ(d.path, "p");
  EXPECT_EQ(d.level, "debug");
  EXPECT_EQ(d.colour, Colour::kRed);
  EXPECT_EQ(d.xyz, (std::vector<double>{0.0, 0.0, 1.0}));
  EXPECT_EQ(d.inner.count, 2);
  EXPECT_FALSE(d.inner.on);
  ASSERT_EQ(d.items.size(), 2U);
  EXPECT_EQ(d.items[1].id, 6);
  EXPECT_EQ(d.items[1].name, "c");
}

TEST(Schema, ErrorsNameFileKeyPathValueAndRange) {
  EXPECT_EQ(error_of("demo: {gain: 2}"), "demo.yaml: demo.gain: got '2', expected a number in [0, 1]");
  EXPECT_EQ(error_of("demo: {frames: 0}"),
            "demo.yaml: demo.frames: got '0', expected an integer in [1, 100]");
  EXPECT_EQ(error_of("demo: {colour: blue}"),
            "demo.yaml: demo.colour: got 'blue', expected one of: red, green");
  EXPECT_EQ(error_of("demo: {level: loud}"),
            "demo.yaml: demo.level: got 'loud', expected one of: info, debug");
  EXPECT_EQ(error_of("demo: {inner: {count: 9}}"),
            "demo.yaml: demo.inner.count: got '9', expected an integer in [1, 8]");
  EXPECT_EQ(error_of("demo: {items: [{id: 1}]}"),
            "demo.yaml: demo.items[0].name: got 'null', expected a name");
  EXPECT_EQ(error_of("demo: {gain: 0.75, frames: 60}"),
            "demo.yaml: demo.frames: got '60', expected at most 50 when gain > 0.5");
  EXPECT_EQ(error_of("demo: {bogus: 1}"), "demo.yaml: demo.bogus: unknown key");
  EXPECT_EQ(error_of("demo: {inner: {bogus: 1}}"), "demo.yaml: demo.inner.bogus: unknown key");
}

TEST(Schema, WritesEveryKeyWithItsComment) {
  Writer w;
  demo_schema().write(Demo{}, w, 1);
  const std::string expected =
      "  # a demo section\n"
      "  gain: 0.25                  # a gain, m, [0, 1]\n"
      "  scale: 1.5                  # a scale, [0.5, 4]\n"
      "  frames: 10                  # [restart] a count, frames, [1, 100]\n"
      "  path: data/x                # [restart] a path\n"
      "  level: info                 # info | debug\n"
      "  colour: green               # a colour, red | green\n"
      "  xyz: [1, 2, 3]              # a point, m, [-5, 5]\n"
      "  inner:                      # [restart] nested\n"
      "    count: 4                  # how many, [1, 8]\n"
      "    on: true                  # switch\n"
      "  items:                      # items\n"
      "    - {id: 1, name: a}\n";
  EXPECT_EQ(w.text(), expected);
}

TEST(Schema, WrittenTextReadsBackToTheSameValues) {
  Demo d;
  d.gain = 0.1 + 0.2;  // not a short decimal
  d.scale = 4.0F / 3.0F;
  d.path = "sim:x # y";
  d.items = {{3, "true"}, {4, "a: b"}};
  Writer w;
  w.entry(0, "demo", "", "");
  demo_schema().write(d, w, 1);
  const Demo back = demo_schema().parse(Map::load_string(w.text(), "w.yaml").map("demo"));
  EXPECT_EQ(back.gain, d.gain);
  EXPECT_EQ(back.scale, d.scale);
  EXPECT_EQ(back.path, d.path);
  ASSERT_EQ(back.items.size(), 2U);
  EXPECT_EQ(back.items[0].name, "true");
  EXPECT_EQ(back.items[1].name, "a: b");
}

TEST(Schema, EmptyListReplacesTheDefault) {
  const Demo d = parse("demo: {items: []}");
  EXPECT_TRUE(d.items.empty());
}

TEST(Schema, RestartPathsComeFromTheEntries) {
  std::vector<std::string> paths;
  demo_schema().restart_paths("demo", paths);
  EXPECT_EQ(paths, (std::vector<std::string>{"demo.frames", "demo.path", "demo.inner"}));
}

TEST(Schema, FormatValueQuotesWhatYamlWouldReadOtherwise) {
  EXPECT_EQ(format_value(std::string("")), "\"\"");
  EXPECT_EQ(format_value(std::string("sim:crossing")), "\"sim:crossing\"");
  EXPECT_EQ(format_value(std::string("false")), "\"false\"");
  EXPECT_EQ(format_value(std::string("12")), "\"12\"");
  EXPECT_EQ(format_value(std::string("127.0.0.1")), "127.0.0.1");
  EXPECT_EQ(format_value(0.314159), "0.314159");
  EXPECT_EQ(format_value(2.0e4), "20000");
  EXPECT_EQ(format_value(-1e9F), "-1e+09");
}

}  // namespace
}  // namespace twinsight::config
