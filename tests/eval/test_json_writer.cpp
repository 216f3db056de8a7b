// The hand-written JSON of the evaluation report: structure, commas, escaping, non-finite numbers.
#include <cmath>
#include <limits>

#include "moccd/eval/json_writer.hpp"

#include <CppUTest/TestHarness.h>

using moccd::eval::json_quote;
using moccd::eval::JsonWriter;

TEST_GROUP(EvalJson){};

TEST(EvalJson, Escaping) {
  STRCMP_EQUAL("\"plain\"", json_quote("plain").c_str());
  STRCMP_EQUAL("\"a\\\"b\\\\c\"", json_quote("a\"b\\c").c_str());
  STRCMP_EQUAL("\"\\n\\t\\r\\b\\f\"", json_quote("\n\t\r\b\f").c_str());
  STRCMP_EQUAL("\"\\u0001\\u001f\"", json_quote("\x01\x1f").c_str());
  STRCMP_EQUAL("\"caf\xc3\xa9/x\"", json_quote("caf\xc3\xa9/x").c_str());  // UTF-8 unchanged
}

TEST(EvalJson, NestedDocument) {
  JsonWriter w;
  w.begin_object();
  w.key("rate").value(0.5);
  w.key("counts").begin_array().value(1).value(2).end_array();
  w.key("empty").begin_array().end_array();
  w.key("inner").begin_object().key("ok").value(true).key("none").null().end_object();
  w.key("name").value("a\"b");
  w.end_object();
  CHECK(w.complete());
  STRCMP_EQUAL(
      "{\n"
      "  \"rate\": 0.5,\n"
      "  \"counts\": [\n"
      "    1,\n"
      "    2\n"
      "  ],\n"
      "  \"empty\": [],\n"
      "  \"inner\": {\n"
      "    \"ok\": true,\n"
      "    \"none\": null\n"
      "  },\n"
      "  \"name\": \"a\\\"b\"\n"
      "}",
      w.text().c_str());
}

TEST(EvalJson, NonFiniteNumbersAreNull) {
  JsonWriter w;
  w.begin_array();
  w.value(std::numeric_limits<double>::infinity());
  w.value(0.125);
  w.value(1e-7);
  w.end_array();
  STRCMP_EQUAL("[\n  null,\n  0.125,\n  1e-07\n]", w.text().c_str());
}

TEST(EvalJson, IncompleteUntilClosed) {
  JsonWriter w;
  CHECK_FALSE(w.complete());
  w.begin_object();
  CHECK_FALSE(w.complete());
  w.end_object();
  CHECK(w.complete());
  STRCMP_EQUAL("{}", w.text().c_str());
}
