#include "study.hpp"

#include <algorithm>
#include <cstdio>

#include <google/protobuf/util/json_util.h>

namespace crater::cli {

namespace {

using google::protobuf::ListValue;
using google::protobuf::Struct;
using google::protobuf::Value;

// At most this many points: a study is a campaign of shots, not a search.
constexpr std::size_t kMaxPoints = 100000;

struct Axis {
  std::string path;
  const ListValue* values;
};

std::vector<Axis> axes_of(const Struct& block, const std::string& field) {
  std::vector<Axis> axes;
  for (const auto& [path, value] : block.fields()) {
    if (!value.has_list_value() || value.list_value().values_size() == 0)
      throw SpecError(field + "." + path, "must be a non-empty list of values");
    if (path.empty() || path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
      throw SpecError(field + "." + path, "is not a proto JSON path such as \"penetration.impactVelocity\"");
    axes.push_back({path, &value.list_value()});
  }
  std::sort(axes.begin(), axes.end(), [](const Axis& a, const Axis& b) { return a.path < b.path; });
  return axes;
}

// Sets `path` (dot-separated) in the spec JSON object, creating objects on
// the way; a component that exists and is not an object cannot hold one.
void set_path(Struct& spec, const std::string& path, const Value& value) {
  Struct* node = &spec;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    const std::string key = path.substr(start, dot - start);
    Value& child = (*node->mutable_fields())[key];
    if (child.kind_case() == Value::KIND_NOT_SET) child.mutable_struct_value();
    if (!child.has_struct_value())
      throw SpecError(path, "'" + key + "' is not an object in the base spec, so it has no field below it");
    node = child.mutable_struct_value();
    start = dot + 1;
  }
  (*node->mutable_fields())[path.substr(start)] = value;
}

std::string to_json(const google::protobuf::Message& message) {
  std::string text;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = false;
  google::protobuf::util::MessageToJsonString(message, &text, options);
  return text;
}

Struct study_object(const std::string& json_text) {
  Value root;
  const auto status = google::protobuf::util::JsonStringToMessage(json_text, &root);
  if (!status.ok()) throw SpecError("study", "is not valid JSON: " + std::string(status.message()));
  if (!root.has_struct_value()) throw SpecError("study", "must be a JSON object");
  for (const auto& [key, value] : root.struct_value().fields()) {
    if (key != "name" && key != "base" && key != "sweep" && key != "zip")
      throw SpecError("study." + key, "is not a study field (name, base, sweep, zip)");
    if (key == "name" && !value.has_string_value()) throw SpecError("study.name", "must be a string");
    if (key != "name" && !value.has_struct_value()) throw SpecError("study." + key, "must be a JSON object");
  }
  return root.struct_value();
}

StudyPoint make_point(std::size_t index, const Struct& base, const Struct& params) {
  StudyPoint point;
  char name[32];
  std::snprintf(name, sizeof name, "p%03zu", index);
  point.name = name;
  point.params = params;
  Struct spec = base;
  for (const auto& [path, value] : params.fields()) set_path(spec, path, value);
  const std::string where = "point " + point.name + " (" + describe_params(params) + ")";
  try {
    point.spec = parse_spec_json(to_json(spec));
    resolve_spec(point.spec);
  } catch (const SpecError& error) {
    std::string message = error.what();
    const std::string prefix = error.field() + ": ";
    if (message.rfind(prefix, 0) == 0) message.erase(0, prefix.size());
    throw SpecError(error.field(), where + ": " + message);
  }
  return point;
}

}  // namespace

std::string value_text(const Value& value) {
  if (value.has_string_value()) return value.string_value();
  std::string text = to_json(value);
  return text;
}

std::string params_json(const Struct& params) { return to_json(params); }

std::string describe_params(const Struct& params) {
  std::vector<std::string> parts;
  for (const auto& [path, value] : params.fields()) parts.push_back(path + "=" + value_text(value));
  std::sort(parts.begin(), parts.end());
  std::string text;
  for (const auto& part : parts) text += (text.empty() ? "" : ", ") + part;
  return text;
}

Study expand_study(const std::string& json_text) {
  Study study;
  study.source = study_object(json_text);
  const auto& fields = study.source.fields();
  study.name = fields.count("name") ? fields.at("name").string_value() : "study";
  if (study.name.empty()) throw SpecError("study.name", "must not be empty");
  const Struct empty;
  const Struct& base = fields.count("base") ? fields.at("base").struct_value() : empty;
  const std::vector<Axis> sweep = axes_of(fields.count("sweep") ? fields.at("sweep").struct_value() : empty, "sweep");
  const std::vector<Axis> zip = axes_of(fields.count("zip") ? fields.at("zip").struct_value() : empty, "zip");
  const int zip_length = zip.empty() ? 1 : zip.front().values->values_size();
  for (const Axis& axis : zip) {
    if (axis.values->values_size() == zip_length) continue;
    std::string lengths;
    for (const Axis& each : zip)
      lengths += (lengths.empty() ? "" : ", ") + each.path + " has " + std::to_string(each.values->values_size());
    throw SpecError("zip", "lists vary together and must have one length: " + lengths);
  }
  for (const Axis& axis : zip) {
    for (const Axis& other : sweep)
      if (axis.path == other.path) throw SpecError("zip." + axis.path, "is also in sweep; give a path once");
  }
  std::size_t count = static_cast<std::size_t>(zip_length);
  for (const Axis& axis : sweep) {
    count *= static_cast<std::size_t>(axis.values->values_size());
    if (count > kMaxPoints) throw SpecError("sweep", "expands to more than " + std::to_string(kMaxPoints) + " points");
  }
  // Mixed-radix counter over the sweep axes (last fastest), zip index inside.
  std::vector<int> digit(sweep.size(), 0);
  for (std::size_t index = 0; index < count; ++index) {
    const int z = static_cast<int>(index % static_cast<std::size_t>(zip_length));
    std::size_t rest = index / static_cast<std::size_t>(zip_length);
    for (std::size_t a = sweep.size(); a-- > 0;) {
      const auto size = static_cast<std::size_t>(sweep[a].values->values_size());
      digit[a] = static_cast<int>(rest % size);
      rest /= size;
    }
    Struct params;
    for (std::size_t a = 0; a < sweep.size(); ++a)
      (*params.mutable_fields())[sweep[a].path] = sweep[a].values->values(digit[a]);
    for (const Axis& axis : zip) (*params.mutable_fields())[axis.path] = axis.values->values(z);
    study.points.push_back(make_point(index, base, params));
  }
  return study;
}

}  // namespace crater::cli
