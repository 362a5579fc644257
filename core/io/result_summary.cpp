#include "io/result_summary.hpp"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/xdmf.hpp"

namespace crater {

namespace {

struct Visit {
  SummaryFigures* figures;
  bool failed = false;
};

herr_t read_one(hid_t group, const char* name, const H5A_info_t*, void* data) {
  auto& visit = *static_cast<Visit*>(data);
  const hid_t attribute = H5Aopen(group, name, H5P_DEFAULT);
  if (attribute < 0) return (visit.failed = true), -1;
  const hid_t type = H5Aget_type(attribute);
  const H5T_class_t kind = H5Tget_class(type);
  if (kind == H5T_FLOAT || kind == H5T_INTEGER) {
    double value = 0.0;
    if (H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) >= 0) visit.figures->numbers[name] = value;
  } else if (kind == H5T_STRING && !H5Tis_variable_str(type)) {
    std::vector<char> text(H5Tget_size(type) + 1, '\0');
    if (H5Aread(attribute, type, text.data()) >= 0) visit.figures->texts[name] = std::string(text.data());
  }
  H5Tclose(type);
  H5Aclose(attribute);
  return 0;
}

}  // namespace

SummaryFigures read_result_summary(const std::string& path) {
  SummaryFigures figures;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open the result " + path);
  const hid_t group = H5Gopen2(file, "summary", H5P_DEFAULT);
  if (group < 0) {
    H5Fclose(file);
    throw std::runtime_error(path + " has no /summary");
  }
  Visit visit{&figures};
  hsize_t index = 0;
  H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_INC, &index, read_one, &visit);
  H5Gclose(group);
  H5Fclose(file);
  if (visit.failed) throw std::runtime_error("cannot read the /summary of " + path);
  return figures;
}

namespace {

// Rows of a dataset (its first dimension), or 0 if absent.
std::size_t rows_of(hid_t group, const char* name) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return 0;
  const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
  if (set < 0) return 0;
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return static_cast<std::size_t>(dims[0]);
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

void write_xdmf_beside(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open the result " + path);
  std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> snapshots;
  if (H5Lexists(file, "fields", H5P_DEFAULT) > 0) {
    const hid_t fields = H5Gopen2(file, "fields", H5P_DEFAULT);
    std::vector<std::string> names;
    H5Literate(fields, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
    std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;  // 0, 1, ..., 10 in index order
    });
    for (const std::string& name : names) {
      const hid_t group = H5Gopen2(fields, name.c_str(), H5P_DEFAULT);
      double time = 0.0;
      if (H5Aexists(group, "time") > 0) {
        const hid_t attribute = H5Aopen(group, "time", H5P_DEFAULT);
        H5Aread(attribute, H5T_NATIVE_DOUBLE, &time);
        H5Aclose(attribute);
      }
      snapshots.push_back({time, {rows_of(group, "nodes"), rows_of(group, "elements")}});
      H5Gclose(group);
    }
    H5Gclose(fields);
  }
  H5Fclose(file);
  write_xdmf(path, snapshots);
}

}  // namespace crater
