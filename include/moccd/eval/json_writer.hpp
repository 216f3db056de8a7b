// A small streaming JSON writer for the evaluation report: objects, arrays, strings with proper
// escaping, numbers (non-finite numbers become null, which JSON has no other way to say).
#pragma once

#include <string>
#include <vector>

namespace moccd {
namespace eval {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& name);  // inside an object, before each value
  JsonWriter& value(const std::string& text);
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& value(double number);
  JsonWriter& value(int number);
  JsonWriter& value(bool flag);
  JsonWriter& null();

  // The document; complete once every object and array is closed.
  const std::string& text() const { return out_; }
  bool complete() const { return open_.empty() && !out_.empty(); }

 private:
  void before_value();
  void newline();

  std::string out_;
  std::vector<char> open_;   // '{' or '[' per open container
  std::vector<bool> empty_;  // whether that container has no element yet
  bool after_key_ = false;
};

// The JSON string literal of text, quotes included.
std::string json_quote(const std::string& text);

}  // namespace eval
}  // namespace moccd
