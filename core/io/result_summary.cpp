#include "io/result_summary.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <vector>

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

}  // namespace crater
