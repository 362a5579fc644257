#pragma once
// A campaign's study file (DESIGN §6, Campaigns):
//   {"name": ..., "base": <JobSpec JSON>, "sweep": {"<path>": [values], ...},
//    "zip": {"<path>": [values], ...}}
// `sweep` is the Cartesian product of its lists, `zip` lists of one length
// that vary together. Paths are proto JSON paths into the spec
// ("penetration.impactVelocity"). Points are numbered p000, p001, ... with
// the sweep paths in lexicographic order, the last varying fastest, and the
// zip index fastest of all. Every point is resolved and validated by the
// core's resolve_spec before anything runs.
#include <string>
#include <vector>

#include <google/protobuf/struct.pb.h>

#include "scene/spec.hpp"

namespace crater::cli {

struct StudyPoint {
  std::string name;                      // p000, ...
  google::protobuf::Struct params;       // path -> value
  v1::JobSpec spec;                      // the point's spec as written (not resolved)
};

struct Study {
  std::string name;
  google::protobuf::Struct source;       // the study file as given
  std::vector<StudyPoint> points;
};

// Parses and expands a study; throws SpecError naming the study field, or
// the point, its path and value, and the spec field the core refused.
Study expand_study(const std::string& json_text);

// "path=value, ..." of a point's parameters, for tables and messages.
std::string describe_params(const google::protobuf::Struct& params);

// The parameters as one JSON object.
std::string params_json(const google::protobuf::Struct& params);

// A Value as compact JSON text.
std::string value_text(const google::protobuf::Value& value);

}  // namespace crater::cli
