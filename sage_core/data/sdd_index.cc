#include "sage_core/data/sdd_index.h"

#include "sage_core/data/data_error.h"
#include "sage_core/data/text_table.h"

namespace sage {

std::vector<SddIndexEntry> ReadSddIndex(const std::string& path) {
  TextTable table(path, TextTable::Separator::kComma);
  if (!table.Next()) throw DataError(path + ": empty file, expected a header row");
  const std::vector<std::size_t> col =
      table.HeaderColumns({"file", "scene", "video", "source", "multiclass_sgcn_split"});
  const std::size_t fields = table.size();
  std::vector<SddIndexEntry> entries;
  while (table.Next()) {
    table.ExpectFields(fields);
    SddIndexEntry e;
    e.file = std::string(table.Field(col[0]));
    e.scene = std::string(table.Field(col[1]));
    e.video = table.Int(col[2], "video");
    e.source = std::string(table.Field(col[3]));
    e.split = std::string(table.Field(col[4]));
    if (e.split != "train" && e.split != "val" && e.split != "test") {
      table.Fail("multiclass_sgcn_split is not train, val or test: '" + e.split + "'");
    }
    if (e.source != "raw" && e.source != "multiclass_sgcn") {
      table.Fail("source is not raw or multiclass_sgcn: '" + e.source + "'");
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace sage
