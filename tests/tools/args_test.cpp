#include "twinsight/tools/args.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace twinsight::tools {
namespace {

// argv for a reader: "cmd" then `args`; the strings live as long as the Argv.
class Argv {
 public:
  explicit Argv(std::vector<std::string> args) : s_(std::move(args)) {
    s_.insert(s_.begin(), "cmd");
    for (std::string& a : s_) p_.push_back(a.data());
  }
  [[nodiscard]] int argc() const { return static_cast<int>(p_.size()); }
  char** argv() { return p_.data(); }
  ArgReader reader() { return ArgReader(argc(), argv()); }

 private:
  std::vector<std::string> s_;
  std::vector<char*> p_;
};

// The message of the ArgError that `f` throws ("" when none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ArgError& e) {
    return e.what();
  }
  return "";
}

TEST(ArgReader, ReadsFlagsValuesAndPositionals) {
  Argv a({"--seq", "A", "--json", "--frames", "12", "file", "--seq", "-B"});
  ArgReader args = a.reader();
  std::vector<std::string> seqs, files;
  int frames = -1;
  bool json = false;
  while (args.next()) {
    if (args.is("--seq")) seqs.push_back(args.value());
    else if (args.is("--frames")) frames = args.integer(-1, 100);
    else if (args.is("--json")) json = true;
    else if (!args.is_flag()) files.push_back(args.arg());
    else args.unknown();
  }
  EXPECT_EQ(seqs, (std::vector<std::string>{"A", "-B"}));  // a value may start with '-'
  EXPECT_EQ(frames, 12);
  EXPECT_TRUE(json);
  EXPECT_EQ(files, std::vector<std::string>{"file"});
  EXPECT_FALSE(args.next());
}

TEST(ArgReader, ValuesTakesEveryArgumentUpToTheNextFlag) {
  Argv a({"--image", "A.png", "B.png", "c.jpg", "--quiet", "--image", "-odd.png", "D.png"});
  ArgReader args = a.reader();
  std::vector<std::string> images;
  bool quiet = false;
  while (args.next()) {
    if (args.is("--image")) {
      for (const std::string& f : args.values()) images.push_back(f);
    } else if (args.is("--quiet")) {
      quiet = true;
    } else {
      args.unknown();
    }
  }
  // The first value may start with '-', as value() allows; later ones end at a flag.
  EXPECT_EQ(images, (std::vector<std::string>{"A.png", "B.png", "c.jpg", "-odd.png", "D.png"}));
  EXPECT_TRUE(quiet);
  Argv none({"--image"});
  ArgReader r = none.reader();
  ASSERT_TRUE(r.next());
  EXPECT_THROW(r.values(), ArgError);
}

TEST(ArgReader, NoArgumentsReadsNothing) {
  Argv a({});
  ArgReader args = a.reader();
  EXPECT_FALSE(args.next());
}

TEST(ArgReader, MissingValueNamesTheFlag) {
  Argv a({"--out"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_EQ(error_of([&] { (void)args.value(); }), "--out needs a value");
}

TEST(ArgReader, MissingNumberNamesTheFlag) {
  Argv a({"--frames"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_EQ(error_of([&] { (void)args.integer<int>(); }), "--frames needs a value");
}

TEST(ArgReader, UnknownFlagIsNamed) {
  Argv a({"--frobnicate"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_EQ(error_of([&] { args.unknown(); }), "unknown argument '--frobnicate'");
}

// The error of `read` on the reader at "FLAG VALUE" ("" when none).
template <typename F>
std::string error_reading(const std::string& flag, const std::string& value, F read) {
  Argv a({flag, value});
  ArgReader args = a.reader();
  EXPECT_TRUE(args.next());
  return error_of([&] { read(args); });
}

TEST(ArgReader, NotANumberNamesFlagAndValue) {
  EXPECT_EQ(error_reading("--frames", "ten", [](ArgReader& r) { (void)r.integer(0, 9); }),
            "--frames: expected an integer in [0, 9], got 'ten'");
  EXPECT_EQ(error_reading("--every", "3x", [](ArgReader& r) { (void)r.integer(1, 100); }),
            "--every: expected an integer in [1, 100], got '3x'");
  EXPECT_EQ(error_reading("--scale", "1.5.2", [](ArgReader& r) { (void)r.real(0.0, 2.0); }),
            "--scale: expected a number in [0, 2], got '1.5.2'");
}

TEST(ArgReader, OutOfRangeNamesFlagValueAndRange) {
  EXPECT_EQ(error_reading("--port", "70000", [](ArgReader& r) { (void)r.integer(1, 65535); }),
            "--port: expected an integer in [1, 65535], got '70000'");
  EXPECT_EQ(error_reading("--iou", "1.5", [](ArgReader& r) { (void)r.real(0.0, 1.0); }),
            "--iou: expected a number in [0, 1], got '1.5'");
  // Beyond int: the type's own range.
  EXPECT_EQ(error_reading("--big", "99999999999", [](ArgReader& r) { (void)r.integer<int>(); }),
            "--big: expected an integer in [-2147483648, 2147483647], got '99999999999'");
  EXPECT_EQ(error_reading("--seed", "-1", [](ArgReader& r) { (void)r.integer<std::uint64_t>(); }),
            "--seed: expected an integer in [0, 18446744073709551615], got '-1'");
}

TEST(ArgReader, ReadsSignedUnsignedAndRealNumbers) {
  Argv a({"--a", "-5", "--b", "+7", "--c", "18446744073709551615", "--d", "-2.5e-1"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_EQ(args.integer<long>(), -5);
  ASSERT_TRUE(args.next());
  EXPECT_EQ(args.integer<int>(), 7);
  ASSERT_TRUE(args.next());
  EXPECT_EQ(args.integer<std::uint64_t>(), UINT64_MAX);
  ASSERT_TRUE(args.next());
  EXPECT_DOUBLE_EQ(args.real(), -0.25);
}

TEST(ArgReader, RejectsNonFiniteAndEmptyNumbers) {
  EXPECT_EQ(error_of([] { (void)parse_real("--x", "nan", -1.0, 1.0); }),
            "--x: expected a number in [-1, 1], got 'nan'");
  EXPECT_EQ(error_of([] { (void)parse_real("--x", "inf", -1.0, 1.0); }),
            "--x: expected a number in [-1, 1], got 'inf'");
  EXPECT_EQ(error_of([] { (void)parse_integer("--n", "", 0, 1); }),
            "--n: expected an integer in [0, 1], got ''");
  EXPECT_EQ(error_of([] { (void)parse_integer("--n", "+", 0, 1); }),
            "--n: expected an integer in [0, 1], got '+'");
  EXPECT_EQ(error_of([] { (void)parse_integer("--n", " 1", 0, 1); }),
            "--n: expected an integer in [0, 1], got ' 1'");
  EXPECT_EQ(parse_unsigned("--n", "+3", 0, 9), 3U);
}

TEST(ArgReader, ChoiceListsTheAllowedValues) {
  Argv a({"--speed", "max", "--speed", "fast", "--k", "x"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_EQ(args.choice({"realtime", "max"}), "max");
  ASSERT_TRUE(args.next());
  EXPECT_EQ(error_of([&] { (void)args.choice({"realtime", "max"}); }),
            "--speed: got 'fast', expected realtime or max");
  ASSERT_TRUE(args.next());
  EXPECT_EQ(error_of([&] { (void)args.choice({"a", "b", "c"}); }),
            "--k: got 'x', expected a, b or c");
}

TEST(ArgReader, BadValueNamesFlagAndValue) {
  Argv a({"--size", "12"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  const std::string v = args.value();
  EXPECT_EQ(error_of([&] { args.bad_value(v, "WxH"); }), "--size: got '12', expected WxH");
}

TEST(ArgReader, ErrorIsAnInvalidArgument) {
  Argv a({"--x"});
  ArgReader args = a.reader();
  ASSERT_TRUE(args.next());
  EXPECT_THROW((void)args.value(), std::invalid_argument);
}

// A usage function that records where it was printed.
int g_usage_calls = 0;
std::FILE* g_usage_out = nullptr;
void test_usage(std::FILE* out) {
  ++g_usage_calls;
  g_usage_out = out;
}

class ReadArgs : public ::testing::Test {
 protected:
  void SetUp() override {
    g_usage_calls = 0;
    g_usage_out = nullptr;
  }
  // Reads `args` taking only "--out VALUE"; the usage text goes to test_usage.
  ArgsRead read(std::vector<std::string> args, HelpFlags help = HelpFlags::kLongAndShort) {
    Argv a(std::move(args));
    ::testing::internal::CaptureStderr();
    const ArgsRead r = read_args(a.argc(), a.argv(), {"twinsight test", test_usage, help},
                                 [&](ArgReader& reader) {
                                   if (!reader.is("--out")) return false;
                                   out_ = reader.value();
                                   return true;
                                 });
    stderr_ = ::testing::internal::GetCapturedStderr();
    return r;
  }
  std::string out_, stderr_;
};

TEST_F(ReadArgs, RunsWhenEveryArgumentIsTaken) {
  EXPECT_EQ(read({"--out", "x"}), ArgsRead::kRun);
  EXPECT_EQ(out_, "x");
  EXPECT_EQ(g_usage_calls, 0);
  EXPECT_EQ(stderr_, "");
  EXPECT_EQ(exit_code(ArgsRead::kRun), 0);
}

TEST_F(ReadArgs, HelpPrintsTheUsageOnStdout) {
  EXPECT_EQ(read({"--help", "--frobnicate"}), ArgsRead::kHelp);  // stops at the help flag
  EXPECT_EQ(g_usage_calls, 1);
  EXPECT_EQ(g_usage_out, stdout);
  EXPECT_EQ(read({"-h"}), ArgsRead::kHelp);
  EXPECT_EQ(exit_code(ArgsRead::kHelp), 0);
}

TEST_F(ReadArgs, ShortHelpIsAnUnknownArgumentForLongOnly) {
  EXPECT_EQ(read({"-h"}, HelpFlags::kLongOnly), ArgsRead::kBadUsage);
  EXPECT_EQ(stderr_, "twinsight test: unknown argument '-h'\n");
  EXPECT_EQ(read({"--help"}, HelpFlags::kLongOnly), ArgsRead::kHelp);
}

TEST_F(ReadArgs, UnknownArgumentPrintsMessageAndUsageOnStderr) {
  EXPECT_EQ(read({"--out", "x", "--frobnicate"}), ArgsRead::kBadUsage);
  EXPECT_EQ(stderr_, "twinsight test: unknown argument '--frobnicate'\n");
  EXPECT_EQ(g_usage_calls, 1);
  EXPECT_EQ(g_usage_out, stderr);
  EXPECT_EQ(exit_code(ArgsRead::kBadUsage), 2);
}

TEST_F(ReadArgs, MissingValueIsBadUsage) {
  EXPECT_EQ(read({"--out"}), ArgsRead::kBadUsage);
  EXPECT_EQ(stderr_, "twinsight test: --out needs a value\n");
}

TEST(UsageError, PrintsMessageAndUsage) {
  g_usage_calls = 0;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(usage_error({"twinsight test", test_usage}, "--rec is required"), 2);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "twinsight test: --rec is required\n");
  EXPECT_EQ(g_usage_calls, 1);
}

}  // namespace
}  // namespace twinsight::tools
