#!/usr/bin/env python3
"""Tests scripts/long_functions over C++ snippets: what it counts as one
function, where it starts and ends, the names it prints and --check."""

import importlib.machinery
import importlib.util
import io
import os
import tempfile
import unittest
from contextlib import redirect_stdout

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                      "..", "..", "scripts", "long_functions")


def load_script():
    loader = importlib.machinery.SourceFileLoader("long_functions", SCRIPT)
    spec = importlib.util.spec_from_loader("long_functions", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


LF = load_script()


def body(lines):
    """`lines` statements, one a line."""
    return "".join(f"  x += {k};\n" for k in range(lines))


class Snippet:
    """Writes a snippet to a temporary .cpp file for the scanner."""

    def __init__(self, text):
        self.text = text

    def __enter__(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "snippet.cpp")
        with open(self.path, "w", encoding="utf-8") as f:
            f.write(self.text)
        return self.path

    def __exit__(self, *exc):
        self.dir.cleanup()


def rows_of(text):
    """(lines, first line, name) of each definition, in file order."""
    with Snippet(text) as path:
        return sorted(LF.functions_in(path), key=lambda r: r[1])


class Shapes(unittest.TestCase):
    # (what, snippet, expected rows (lines, first line, name))
    CASES = [
        ("plain function", "int f(int x) {\n" + body(3) + "  return x;\n}\n",
         [(6, 1, "f")]),
        ("multi-line signature",
         "static std::vector<int>\nmake(int a,\n     int b) {\n" + body(2) + "}\n",
         [(6, 1, "make")]),
        ("template and qualified name",
         "template <typename T, int N = 3>\nT Box<T>::area() const noexcept {\n"
         "  return T{};\n}\n",
         [(4, 1, "Box<T>::area")]),
        ("trailing return type", "auto g() -> std::pair<int, int> {\n  return {1, 2};\n}\n",
         [(3, 1, "g")]),
        ("constructor with initializer list, braces and parentheses",
         "World::World(const Config& c)\n    : impl_{std::make_unique<Impl>(c)},\n"
         "      n_(c.n), v_{1, 2} {\n" + body(2) + "}\n",
         [(6, 1, "World::World")]),
        ("lambdas count in the function that holds them",
         "void run() {\n  auto f = [&](int a) {\n" + body(4) + "  };\n"
         "  std::sort(v.begin(), v.end(), [](int a, int b) { return a < b; });\n}\n",
         [(9, 1, "run")]),
        ("namespaces and a class with inline methods",
         "namespace a::b {\nnamespace {\nstruct S {\n public:\n  int m() const {\n"
         "    return 1;\n  }\n private:\n  void n() { }\n  int k_ = 0;\n};\n}  // namespace\n"
         "void S2::p() {\n}\n}  // namespace a::b\n",
         [(3, 5, "m"), (1, 9, "n"), (2, 13, "S2::p")]),
        ("data, enums and control flow are no functions",
         "enum class E : int { A, B };\nconst int kTable[] = {1, 2, 3};\n"
         "constexpr std::array<int, 2> kPair{4, 5};\nstruct P { int x{0}; };\n"
         "extern \"C\" {\nint c_api(void) {\n  if (x) { return 1; }\n  return 0;\n}\n}\n",
         [(4, 6, "c_api")]),
        ("comments, strings and characters hide their braces",
         "int h() {\n  // } not here\n  const char* s = \"}{\";\n  /* { */ char c = '}';\n"
         "  auto r = R\"(})\";\n  int big = 1'000'000;\n  return 0;\n}\nint after() { return 1; }\n",
         [(8, 1, "h"), (1, 9, "after")]),
        ("preprocessor lines and operators",
         "#define OPEN {\nbool operator==(const A& a, const B& b) {\n  return true;\n}\n"
         "void C::operator()(int) const {\n}\n",
         [(3, 2, "operator=="), (2, 5, "C::operator()")]),
        ("a lambda bound to a name at namespace scope",
         "const auto square = [](double v) {\n  return v * v;\n};\n",
         [(3, 1, "square")]),
        ("a test macro", "TEST(Suite, Name) {\n  EXPECT_EQ(1, 1);\n}\n",
         [(3, 1, "TEST")]),
    ]

    def test_shapes(self):
        for what, text, expected in self.CASES:
            with self.subTest(what):
                self.assertEqual(rows_of(text), expected)


class CommandLine(unittest.TestCase):
    def run_main(self, argv):
        out = io.StringIO()
        with redirect_stdout(out):
            rc = LF.main(argv)
        return rc, out.getvalue().splitlines()

    def test_lists_longest_first_over_the_limit_and_check_fails(self):
        text = ("void short_one() {\n" + body(3) + "}\n"
                "void long_one() {\n" + body(10) + "}\n"
                "void middle() {\n" + body(6) + "}\n")
        with Snippet(text) as path:
            rc, lines = self.run_main(["--max", "5", "--check", path])
            self.assertEqual(rc, 1)
            self.assertEqual(lines, [f"12 {path}:6 long_one", f"8 {path}:18 middle"])
            rc, lines = self.run_main(["--max", "12", "--check", path])
            self.assertEqual((rc, lines), (0, []))
            rc, lines = self.run_main(["--max", "5", path])
            self.assertEqual(rc, 0)
            self.assertEqual(len(lines), 2)

    def test_default_limit_is_80(self):
        with Snippet("void f() {\n" + body(78) + "}\nvoid g() {\n" + body(79) + "}\n") as path:
            rc, lines = self.run_main(["--check", path])
            self.assertEqual((rc, lines), (1, [f"81 {path}:81 g"]))

    def test_missing_path_is_an_error(self):
        rc, _ = self.run_main(["/nonexistent/place"])
        self.assertEqual(rc, 2)


if __name__ == "__main__":
    unittest.main()
