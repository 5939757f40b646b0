// The three output formats print the same fields.
#include <gtest/gtest.h>
#include <google/protobuf/util/json_util.h>

#include <sstream>

#include "output.h"
#include "pendular/v1/bridge.pb.h"
#include "pendular/v1/server.pb.h"
#include "pendular/v1/experiments.pb.h"

#include <algorithm>

namespace {

using pendular::client::Format;

pendular::v1::ServerInfoResponse sample() {
  pendular::v1::ServerInfoResponse r;
  r.set_version("1.2.3");
  r.set_uptime_s(12.5);
  r.set_data_dir("/tmp/a,b");
  r.set_workers(2);
  return r;
}

TEST(Output, JsonRoundTripsThroughProtobuf) {
  std::ostringstream s;
  print_message(sample(), Format::json, s);
  pendular::v1::ServerInfoResponse back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(s.str(), &back).ok()) << s.str();
  EXPECT_EQ(back.version(), "1.2.3");
  EXPECT_DOUBLE_EQ(back.uptime_s(), 12.5);
  EXPECT_NE(s.str().find("\"uptime_s\""), std::string::npos) << "proto field names are kept";
  EXPECT_NE(s.str().find("\"git_revision\""), std::string::npos) << "defaults are printed";
}

TEST(Output, CsvHasHeaderAndQuotedRow) {
  std::ostringstream s;
  print_message(sample(), Format::csv, s);
  const std::string text = s.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), "version,git_revision,uptime_s,data_dir,workers,listen,schema_version,pid");
  EXPECT_NE(text.find("\"/tmp/a,b\""), std::string::npos) << text;
}

TEST(Output, TableListsEveryField) {
  std::ostringstream s;
  print_message(sample(), Format::table, s);
  for (const char* f : {"version", "uptime_s", "data_dir", "workers"})
    EXPECT_NE(s.str().find(f), std::string::npos) << f;
  EXPECT_NE(s.str().find("12.5"), std::string::npos);
}

TEST(Output, RowsAsJsonArray) {
  auto a = sample(), b = sample();
  b.set_version("9");
  std::ostringstream s;
  print_rows({&a, &b}, Format::json, s);
  EXPECT_EQ(s.str().front(), '[');
  EXPECT_NE(s.str().find("\"9\""), std::string::npos);
}

TEST(Output, UnknownFormatIsRejected) { EXPECT_THROW(pendular::client::parse_format("xml"), std::invalid_argument); }

}  // namespace

namespace {

TEST(Output, RowsKeepColumnsAlignedWhenOptionalFieldsAreUnset) {
  pendular::v1::Bridge a, b;
  a.set_stable(true);
  a.set_label("stable");
  b.set_label("non-physical");  // stable unknown: its cell must stay empty, not shift the label left
  std::ostringstream s;
  print_rows({&a, &b}, Format::csv, s);
  std::istringstream in(s.str());
  std::string header, row_a, row_b;
  std::getline(in, header);
  std::getline(in, row_a);
  std::getline(in, row_b);
  auto count = [](const std::string& t) { return std::count(t.begin(), t.end(), ','); };
  EXPECT_EQ(count(row_a), count(header));
  EXPECT_EQ(count(row_b), count(header));
  EXPECT_NE(row_b.find(",,non-physical"), std::string::npos) << row_b;
}

// An unset optional field is "not known": null in to_json_with_nulls (also inside repeated
// messages; plain to_json leaves it out), n/a in a table, an empty cell in CSV rows; never 0.
TEST(Output, UnsetOptionalFieldsAreNullAndNotApplicable) {
  pendular::v1::CampaignSummary s;
  auto* row = s.add_rows();
  row->set_jobs(1);
  row->set_cohesion_stderr_pa(0.0);
  std::ostringstream json;
  json << pendular::client::to_json_with_nulls(s);
  EXPECT_NE(json.str().find("\"cohesion_pa\":null"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"dry_friction_deg\":null"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"cohesion_stderr_pa\":0"), std::string::npos) << json.str();
  pendular::v1::CampaignSummary back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json.str(), &back).ok()) << json.str();
  EXPECT_FALSE(back.rows(0).has_cohesion_pa());
  EXPECT_TRUE(back.rows(0).has_cohesion_stderr_pa());
  EXPECT_EQ(pendular::client::to_json(s).find("null"), std::string::npos) << "left out, as documented";
  std::ostringstream table, csv;
  print_rows({row}, Format::table, table);
  EXPECT_NE(table.str().find("n/a"), std::string::npos) << table.str();
  print_rows({row}, Format::csv, csv);
  EXPECT_EQ(csv.str().find("n/a"), std::string::npos) << csv.str();
}

}  // namespace
