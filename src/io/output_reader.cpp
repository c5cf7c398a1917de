#include "fedem/io/output_reader.hpp"

#include <filesystem>

#include "detail/hdf5_util.hpp"
#include "fedem/core/error.hpp"

namespace fedem::io {

using detail::H5Handle;

struct OutputFile::Impl {
  H5Handle file;
};

OutputFile::OutputFile(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such output file");
  H5E_BEGIN_TRY { impl_->file = H5Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)); }
  H5E_END_TRY;
  if (!impl_->file.valid()) throw InputError(path + ": not an HDF5 file");
  if (H5Aexists(impl_->file.get(), "format") <= 0 ||
      detail::read_string_attribute(impl_->file.get(), "format") != "fedem-output")
    throw InputError(path + ": not a fedem-run output (no format = fedem-output attribute)");
}

OutputFile::~OutputFile() = default;

std::vector<std::string> OutputFile::series_names() const {
  std::vector<std::string> names;
  if (!detail::exists(impl_->file.get(), "/series")) return names;
  H5Handle g = detail::open_group(impl_->file.get(), "series");
  hsize_t count = 0;
  H5Gget_num_objs(g.get(), &count);
  for (hsize_t k = 0; k < count; ++k) {
    char buf[512];
    H5Gget_objname_by_idx(g.get(), k, buf, sizeof buf);
    names.emplace_back(buf);
  }
  return names;
}

OutputSeries OutputFile::series(const std::string& name) const {
  const std::string where = "/series/" + name;
  if (!detail::exists(impl_->file.get(), where)) {
    std::string present;
    for (const std::string& n : series_names()) present += (present.empty() ? "" : ", ") + n;
    throw InputError(path_ + ": no series '" + name + "' (recorded: " + present + ")");
  }
  OutputSeries s;
  s.name = name;
  s.values = detail::read_doubles(impl_->file.get(), where);
  H5Handle d(detail::check(H5Dopen2(impl_->file.get(), where.c_str(), H5P_DEFAULT), "open " + where));
  if (H5Aexists(d.get(), "units") > 0) s.units = detail::read_string_attribute(d.get(), "units");
  if (H5Aexists(d.get(), "meaning") > 0) s.meaning = detail::read_string_attribute(d.get(), "meaning");
  return s;
}

std::string OutputFile::attribute(const std::string& name) const {
  if (H5Aexists(impl_->file.get(), name.c_str()) <= 0) return "";
  return detail::read_string_attribute(impl_->file.get(), name);
}

OutputProfile OutputFile::profile(const std::string& name, long stage) const {
  const std::string where = "/profiles/" + name + "/" + detail::stage_group(stage);
  if (!detail::exists(impl_->file.get(), where))
    throw InputError(path_ + ": no profile '" + name + "' at stage " + std::to_string(stage) + " (" + where + ")");
  OutputProfile p;
  p.s = detail::read_doubles(impl_->file.get(), where + "/s");
  p.displacement = detail::read_doubles(impl_->file.get(), where + "/displacement");
  if (detail::exists(impl_->file.get(), where + "/tension"))
    p.tension = detail::read_doubles(impl_->file.get(), where + "/tension");
  return p;
}

long OutputFile::stage_count() const {
  if (!detail::exists(impl_->file.get(), "/stages/steps")) return 0;
  H5Handle d(detail::check(H5Dopen2(impl_->file.get(), "/stages/steps", H5P_DEFAULT), "open /stages/steps"));
  return static_cast<long>(detail::size_of(d.get()));
}

std::vector<std::string> OutputFile::stage_names() const {
  std::vector<std::string> names;
  if (!detail::exists(impl_->file.get(), "/stages/name")) return names;
  H5Handle d(detail::check(H5Dopen2(impl_->file.get(), "/stages/name", H5P_DEFAULT), "open /stages/name"));
  const std::size_t n = detail::size_of(d.get());
  if (n == 0) return names;
  H5Handle type = detail::string_type();
  std::vector<char*> text(n, nullptr);
  detail::check_status(H5Dread(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), "read /stages/name");
  for (char* t : text) names.emplace_back(t ? t : "");
  H5Handle space(detail::check(H5Dget_space(d.get()), "dataspace of /stages/name"));
  H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, text.data());
  return names;
}

bool OutputFile::has_summary() const { return detail::exists(impl_->file.get(), "/summary"); }

double OutputFile::summary(const std::string& name) const {
  if (!has_summary()) throw InputError(path_ + ": the run has no summary (it did not finish)");
  H5Handle g = detail::open_group(impl_->file.get(), "summary");
  if (H5Aexists(g.get(), name.c_str()) <= 0) throw InputError(path_ + ": /summary has no attribute '" + name + "'");
  H5Handle a(detail::check(H5Aopen(g.get(), name.c_str(), H5P_DEFAULT), "open attribute " + name));
  H5Handle t(H5Aget_type(a.get()));
  const bool integer = H5Tget_class(t.get()) == H5T_INTEGER;
  return integer ? static_cast<double>(detail::read_long_attribute(g.get(), name)) : detail::read_double_attribute(g.get(), name);
}

std::string OutputFile::summary_text(const std::string& name) const {
  if (!has_summary()) throw InputError(path_ + ": the run has no summary (it did not finish)");
  H5Handle g = detail::open_group(impl_->file.get(), "summary");
  if (H5Aexists(g.get(), name.c_str()) <= 0) throw InputError(path_ + ": /summary has no attribute '" + name + "'");
  return detail::read_string_attribute(g.get(), name);
}

bool OutputFile::has_summary_attribute(const std::string& name) const {
  if (!has_summary()) return false;
  H5Handle g = detail::open_group(impl_->file.get(), "summary");
  return H5Aexists(g.get(), name.c_str()) > 0;
}

std::vector<std::size_t> stage_end_rows(const std::vector<double>& stage) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < stage.size(); ++i)
    if (i + 1 == stage.size() || stage[i + 1] != stage[i]) rows.push_back(i);
  return rows;
}

std::vector<std::size_t> reference_rows(const std::vector<double>& stage, bool stage_ends_only, int from_stage) {
  std::vector<std::size_t> rows;
  if (stage_ends_only) {
    rows = stage_end_rows(stage);
  } else {
    rows.resize(stage.size());
    for (std::size_t i = 0; i < stage.size(); ++i) rows[i] = i;
  }
  if (from_stage > 0)
    std::erase_if(rows, [&](std::size_t r) { return stage[r] < static_cast<double>(from_stage); });
  return rows;
}

}  // namespace fedem::io
