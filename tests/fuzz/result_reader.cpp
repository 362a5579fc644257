// The result loader of result_reader.hpp over the HDF5 C API (1.10): the image
// is opened with the core (in-memory) driver, every handle is closed by its
// owner on every path, and every size a header claims is checked before a
// buffer is made for it.
#include "result_reader.hpp"

#include <hdf5.h>

#include <utility>

namespace crater::fuzz {

namespace {

// One HDF5 identifier and the function that closes it.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw ResultReadError("cannot open " + what);
  }
  ~Handle() { close_(id_); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Link or attribute names, collected without leaving C++ exceptions in the
// library's iteration.
struct NameList {
  std::vector<std::string> names;
  bool failed = false;
};

// The iteration callback of H5Aiterate2 (Info = H5A_info_t) and H5Literate
// (Info = H5L_info_t).
template <class Info>
herr_t collect_name(hid_t, const char* name, const Info*, void* data) {
  auto* list = static_cast<NameList*>(data);
  try {
    list->names.emplace_back(name);
    return 0;
  } catch (...) {
    list->failed = true;
    return -1;
  }
}

std::vector<std::string> attribute_names(hid_t object, const std::string& where) {
  NameList list;
  hsize_t index = 0;
  if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_NATIVE, &index, collect_name<H5A_info_t>, &list) < 0 ||
      list.failed)
    throw ResultReadError("cannot list the attributes of " + where);
  return list.names;
}

std::vector<std::string> link_names(hid_t group, const std::string& where) {
  NameList list;
  hsize_t index = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_NATIVE, &index, collect_name<H5L_info_t>, &list) < 0 || list.failed)
    throw ResultReadError("cannot list the members of " + where);
  return list.names;
}

std::size_t value_count(hid_t space, const std::string& what) {
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  if (count < 0) throw ResultReadError(what + ": unreadable dataspace");
  if (static_cast<std::size_t>(count) > kMaxResultValues)
    throw ResultReadError(what + ": claims " + std::to_string(count) + " values");
  return static_cast<std::size_t>(count);
}

bool is_number(H5T_class_t type_class) { return type_class == H5T_FLOAT || type_class == H5T_INTEGER; }

// A fixed-length string, the only kind crater writes. Variable-length ones
// live in the file's global heap, whose reader in Debian's libhdf5 1.10.8
// overruns its buffer on a corrupted heap (found by fuzz_result: H5HG_read,
// regressions/result/vlen-string-global-heap-overrun.h5): they are refused
// without being read.
std::string read_string_attribute(hid_t attribute, hid_t type, std::size_t image_size, const std::string& what) {
  const htri_t variable = H5Tis_variable_str(type);
  if (variable < 0) throw ResultReadError(what + ": unreadable string type");
  if (variable > 0) throw ResultReadError(what + ": a variable-length string (crater writes fixed-length ones)");
  const std::size_t size = H5Tget_size(type);
  // A fixed-length string is stored in the file: it cannot be longer than it.
  if (size == 0 || size > image_size) throw ResultReadError(what + ": string of " + std::to_string(size) + " bytes");
  // The file's own type in memory: HDF5 converts no string between character sets.
  Handle memory_type(H5Tcopy(type), H5Tclose, what + " string type");
  std::string buffer(size, '\0');
  if (H5Aread(attribute, memory_type, buffer.data()) < 0) throw ResultReadError(what + ": unreadable");
  return buffer.substr(0, buffer.find('\0'));
}

// Scalar number and string attributes of `object` (DESIGN §5 has no other kind).
void read_attributes(hid_t object, const std::string& where, std::size_t image_size,
                     std::map<std::string, std::string>& texts, std::map<std::string, double>& numbers) {
  for (const std::string& name : attribute_names(object, where)) {
    const std::string what = where + " attribute " + name;
    Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, what);
    Handle type(H5Aget_type(attribute), H5Tclose, what + " type");
    Handle space(H5Aget_space(attribute), H5Sclose, what + " dataspace");
    if (value_count(space, what) != 1) throw ResultReadError(what + ": not a single value");
    const H5T_class_t type_class = H5Tget_class(type);
    if (type_class == H5T_STRING) {
      texts[name] = read_string_attribute(attribute, type, image_size, what);
    } else if (is_number(type_class)) {
      double value = 0.0;
      if (H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) < 0) throw ResultReadError(what + ": unreadable");
      numbers[name] = value;
    } else {
      throw ResultReadError(what + ": neither a number nor a string");
    }
  }
}

// Every 1-D numeric dataset of /history, all of one length; members of other
// kinds are passed over, as the Python loader passes over non-datasets.
std::map<std::string, std::vector<double>> read_history(hid_t file) {
  std::map<std::string, std::vector<double>> history;
  Handle group(H5Gopen2(file, "history", H5P_DEFAULT), H5Gclose, "/history");
  for (const std::string& name : link_names(group, "/history")) {
    const std::string what = "/history/" + name;
    Handle dataset(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose, what);
    if (H5Iget_type(dataset) != H5I_DATASET) continue;
    Handle space(H5Dget_space(dataset), H5Sclose, what + " dataspace");
    Handle type(H5Dget_type(dataset), H5Tclose, what + " type");
    if (H5Sget_simple_extent_ndims(space) != 1) throw ResultReadError(what + ": not 1-D");
    if (!is_number(H5Tget_class(type))) throw ResultReadError(what + ": not numeric");
    std::vector<double> values(value_count(space, what));
    if (!values.empty() && H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      throw ResultReadError(what + ": unreadable");
    if (!history.empty() && history.begin()->second.size() != values.size())
      throw ResultReadError(what + ": " + std::to_string(values.size()) + " rows, /history/" +
                            history.begin()->first + " has " + std::to_string(history.begin()->second.size()));
    history.emplace(name, std::move(values));
  }
  return history;
}

bool has_link(hid_t file, const char* name) {
  const htri_t exists = H5Lexists(file, name, H5P_DEFAULT);
  if (exists < 0) throw ResultReadError(std::string("cannot look up /") + name);
  return exists > 0;
}

}  // namespace

ResultContents read_result_image(const void* image, std::size_t size) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the exceptions here
  if (image == nullptr || size == 0) throw ResultReadError("empty file");
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
  if (H5Pset_fapl_core(access, 1 << 16, 0) < 0 || H5Pset_file_image(access, const_cast<void*>(image), size) < 0)
    throw ResultReadError("cannot set up the in-memory file");
  Handle file(H5Fopen("result-image.h5", H5F_ACC_RDONLY, access), H5Fclose, "the file (not HDF5?)");

  ResultContents contents;
  read_attributes(file, "/", size, contents.text_attributes, contents.number_attributes);
  if (has_link(file, "history")) contents.history = read_history(file);
  if (has_link(file, "summary")) {
    Handle summary(H5Gopen2(file, "summary", H5P_DEFAULT), H5Gclose, "/summary");
    read_attributes(summary, "/summary", size, contents.summary_texts, contents.summary_numbers);
  }
  return contents;
}

}  // namespace crater::fuzz
