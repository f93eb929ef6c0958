#include <gtest/gtest.h>

#include <netcdf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "hps/io/netcdf_file.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"
#include "tests/support/test_folder.hpp"

// The NetCDF file read back through the C API: the Result's numbers bit
// for bit, in the documented layout (docs/python.md, "NetCDF layout").

namespace hps::io {
namespace {

class NetCdfReader {
 public:
  explicit NetCdfReader(const std::string& path) { EXPECT_EQ(nc_open(path.c_str(), NC_NOWRITE, &id_), NC_NOERR); }
  ~NetCdfReader() { nc_close(id_); }
  std::vector<double> doubles(const char* name, std::vector<std::size_t>* shape = nullptr) const {
    int var = 0, dims = 0;
    EXPECT_EQ(nc_inq_varid(id_, name, &var), NC_NOERR) << name;
    EXPECT_EQ(nc_inq_varndims(id_, var, &dims), NC_NOERR);
    std::vector<int> ids(dims);
    nc_inq_vardimid(id_, var, ids.data());
    std::size_t size = 1;
    for (int d : ids) {
      std::size_t n = 0;
      nc_inq_dimlen(id_, d, &n);
      size *= n;
      if (shape) shape->push_back(n);
    }
    std::vector<double> out(size);
    EXPECT_EQ(nc_get_var_double(id_, var, out.data()), NC_NOERR) << name;
    return out;
  }
  std::string text_attribute(const char* name) const {
    std::size_t length = 0;
    EXPECT_EQ(nc_inq_attlen(id_, NC_GLOBAL, name, &length), NC_NOERR) << name;
    std::string out(length, '\0');
    nc_get_att_text(id_, NC_GLOBAL, name, out.data());
    return out;
  }

 private:
  int id_ = -1;
};

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

TEST(NetCdfFile, MonteCarloTablesAndTrajectoriesReadBackBitForBit) {
  const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");
  uq::RunOptions o = s.study;
  o.method = uq::Method::MonteCarlo;
  o.mc.samples = 70;  // more than one chunk of 64 samples
  o.keep_samples = true;
  uq::RunSummary summary;
  const uq::Result r = uq::run(s, o, &summary);

  const testing::TestFolder folder;
  const std::string path = (folder / "result.nc").string();
  write_netcdf_file(path, s, "# the text\n", o, r, summary, nullptr);
  const NetCdfReader nc(path);
  std::vector<std::size_t> shape;
  const std::vector<double> mean = nc.doubles("mean", &shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{121, 4}));
  EXPECT_TRUE(same_bits(mean.data(), r.mean.data(), mean.size()));
  const std::vector<double> se = nc.doubles("mean_se");
  EXPECT_TRUE(same_bits(se.data(), r.mean_standard_error.data(), se.size()));
  const std::vector<double> std_dev = nc.doubles("std");
  EXPECT_EQ(std_dev[5], std::sqrt(r.variance(1, 1)));

  shape.clear();
  const std::vector<double> trajectories = nc.doubles("trajectory", &shape);
  ASSERT_EQ(shape, (std::vector<std::size_t>{70, 121, 4}));
  for (std::size_t i = 0; i < 70; ++i) {
    const Eigen::MatrixXd& v = r.samples[i].values;
    EXPECT_TRUE(same_bits(trajectories.data() + i * 121 * 4, v.data(), v.size())) << "sample " << i;
  }
  const std::vector<double> k0 = nc.doubles("k0");
  EXPECT_EQ(k0[69], r.samples[69].theta(0));
  EXPECT_EQ(nc.text_attribute("scenario"), "# the text\n");
  EXPECT_EQ(nc.text_attribute("method"), "mc");
}

TEST(NetCdfFile, AnUnwritableFileIsNamedAndLeavesNothing) {
  const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");
  uq::RunOptions o = s.study;
  o.method = uq::Method::MonteCarlo;
  o.mc.samples = 4;
  const uq::Result r = uq::run(s, o);
  const testing::TestFolder folder;
  const std::string path = (folder / "no" / "such" / "result.nc").string();
  try {
    write_netcdf_file(path, s, "", o, r, {}, nullptr);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("result.nc"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

}  // namespace
}  // namespace hps::io
