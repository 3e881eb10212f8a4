#include "server/views/view_service.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/io/base/endian.h"
#include "core/io/cloud_io.h"
#include "server/storage/data_directory.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::views {
namespace {

constexpr const char* kCloudId = "ds_00000000000000000000000000000001";

// The view service over a real store and blob folder, behind an in-process gRPC server.
class ViewServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { Start({}); }
  void TearDown() override { Stop(); }

  void Start(ViewCacheOptions options) {
    auto dir = storage::DataDirectory::Open(tmp_.path() / "data");
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(*dir);
    blobs_ = std::make_unique<storage::BlobStore>(*dir_);
    storage::SqliteMetadataStoreOptions store_options;
    store_options.blob_exists = [this](std::string_view sha) { return blobs_->Exists(sha); };
    auto store = storage::SqliteMetadataStore::Open(dir_->database_path(), store_options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(*store);
    auth_ = std::make_unique<services::CallerAuth>(*store_, false);
    service_ = std::make_unique<ViewServiceImpl>(*store_, *blobs_, *auth_, options);
    grpc::ServerBuilder builder;
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    stub_ = v1::ViewService::NewStub(server_->InProcessChannel({}));
  }

  void Stop() {
    if (server_) server_->Shutdown();
    server_.reset();
    service_.reset();
    auth_.reset();
    store_.reset();
    blobs_.reset();
    dir_.reset();
  }

  // Stores `bytes` as a dataset of `kind` owned by `owner`.
  void AddDataset(const std::string& id, const std::string& bytes,
                  storage::DatasetKind kind = storage::DatasetKind::kPointCloud, const std::string& owner = "") {
    auto blob = blobs_->PutBytes(bytes);
    ASSERT_TRUE(blob.ok()) << blob.error().ToString();
    storage::DatasetRecord record;
    record.id = id;
    record.name = "scan.ply";
    record.kind = kind;
    record.owner = owner;
    record.files.push_back({"scan.ply", blob->sha256, blob->size, "application/ply"});
    auto inserted = store_->InsertDataset(record);
    ASSERT_TRUE(inserted.ok()) << inserted.error().ToString();
  }

  // A georeferenced 200 x 200 floor, 2 cm apart, with intensity, as PLY bytes.
  std::string FloorPly(int n = 200) {
    PointCloud cloud(Eigen::Vector3d(500000.0, 4000000.0, 100.0));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) cloud.AddGlobal(Eigen::Vector3d(500000.0 + 0.02 * i, 4000000.0 + 0.02 * j, 100.0));
    }
    cloud.intensity().assign(cloud.size(), 0.5f);
    const std::string path = tmp_.File("floor.ply");
    EXPECT_TRUE(io::WritePointCloud(path, cloud).ok());
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  grpc::Status Index(const std::string& id, v1::ViewIndex* index) {
    grpc::ClientContext context;
    v1::GetViewIndexRequest request;
    request.set_dataset_id(id);
    return stub_->GetViewIndex(&context, request, index);
  }

  grpc::Status Tiles(const std::string& id, const std::vector<uint32_t>& tiles, std::vector<v1::ViewTile>* out) {
    grpc::ClientContext context;
    v1::GetViewTilesRequest request;
    request.set_dataset_id(id);
    for (uint32_t t : tiles) request.add_tiles(t);
    auto reader = stub_->GetViewTiles(&context, request);
    v1::ViewTile tile;
    while (reader->Read(&tile)) out->push_back(tile);
    return reader->Finish();
  }

  testing::TempDir tmp_;
  std::unique_ptr<storage::DataDirectory> dir_;
  std::unique_ptr<storage::BlobStore> blobs_;
  std::unique_ptr<storage::SqliteMetadataStore> store_;
  std::unique_ptr<services::CallerAuth> auth_;
  std::unique_ptr<ViewServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<v1::ViewService::Stub> stub_;
};

TEST_F(ViewServiceTest, IndexIsBuiltOnceAndTilesHoldEveryPoint) {
  AddDataset(kCloudId, FloorPly());
  v1::ViewIndex index;
  ASSERT_TRUE(Index(kCloudId, &index).ok());
  EXPECT_TRUE(index.built_now());
  EXPECT_EQ(index.point_count(), 40000u);
  EXPECT_DOUBLE_EQ(index.origin().x(), 500000.0);
  EXPECT_NEAR(index.bounds().max().x(), 500003.98, 1e-4);
  ASSERT_EQ(index.channels_size(), 1);
  EXPECT_EQ(index.channels(0), "intensity");
  ASSERT_GT(index.tiles_size(), 1);
  EXPECT_EQ(index.tiles(0).parent(), -1);
  EXPECT_DOUBLE_EQ(index.cube_min().x(), index.bounds().min().x());
  EXPECT_GE(index.cube_size(), 3.98);

  v1::ViewIndex again;
  ASSERT_TRUE(Index(kCloudId, &again).ok());
  EXPECT_FALSE(again.built_now());
  EXPECT_EQ(again.tiles_size(), index.tiles_size());

  std::vector<uint32_t> all;
  for (int t = 0; t < index.tiles_size(); ++t) all.push_back(static_cast<uint32_t>(t));
  std::vector<v1::ViewTile> tiles;
  ASSERT_TRUE(Tiles(kCloudId, all, &tiles).ok());
  uint64_t points = 0;
  for (const v1::ViewTile& tile : tiles) {
    const v1::ViewTileInfo& info = index.tiles(static_cast<int>(tile.tile()));
    const double cell = index.cube_size() / static_cast<double>(1u << info.level());
    const double x0 = index.cube_min().x() + cell * info.x();
    ASSERT_EQ(tile.positions().size(), 12u * tile.point_count());
    ASSERT_EQ(tile.intensity().size(), 2u * tile.point_count());
    points += tile.point_count();
    for (uint32_t k = 0; k < tile.point_count(); ++k) {
      const auto* p = reinterpret_cast<const uint8_t*>(tile.positions().data()) + 12 * k;
      const double x = index.origin().x() + io::LoadLE<float>(p);
      EXPECT_GE(x, x0 - 1e-5);
      EXPECT_LE(x, x0 + cell + 1e-5);
      EXPECT_NEAR(index.origin().z() + io::LoadLE<float>(p + 8), 100.0, 1e-5);
    }
  }
  EXPECT_EQ(points, 40000u);
}

TEST_F(ViewServiceTest, ViewSurvivesARestartThroughTheDerivedCache) {
  AddDataset(kCloudId, FloorPly(50));
  v1::ViewIndex first;
  ASSERT_TRUE(Index(kCloudId, &first).ok());
  EXPECT_TRUE(first.built_now());
  Stop();
  Start({});
  v1::ViewIndex second;
  ASSERT_TRUE(Index(kCloudId, &second).ok());
  EXPECT_FALSE(second.built_now());
  EXPECT_EQ(second.point_count(), 2500u);
}

TEST_F(ViewServiceTest, LargeTilesComeInParts) {
  Stop();
  ViewCacheOptions options;
  options.lod.max_levels = 1;  // every point in the root tile
  Start(options);
  AddDataset(kCloudId, FloorPly(300));
  v1::ViewIndex index;
  ASSERT_TRUE(Index(kCloudId, &index).ok());
  ASSERT_EQ(index.tiles_size(), 1);
  std::vector<v1::ViewTile> parts;
  ASSERT_TRUE(Tiles(kCloudId, {0}, &parts).ok());
  ASSERT_EQ(parts.size(), 2u);  // 90000 points: 65536 + 24464
  EXPECT_EQ(parts[0].first_point(), 0u);
  EXPECT_EQ(parts[0].point_count(), 65536u);
  EXPECT_EQ(parts[1].first_point(), 65536u);
  EXPECT_EQ(parts[1].point_count(), 90000u - 65536u);
}

TEST_F(ViewServiceTest, BadRequestsGetClearStatuses) {
  AddDataset(kCloudId, FloorPly(20));
  v1::ViewIndex index;
  EXPECT_EQ(Index("ds_00000000000000000000000000000009", &index).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Index("../etc", &index).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  std::vector<v1::ViewTile> tiles;
  EXPECT_EQ(Tiles(kCloudId, {}, &tiles).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const grpc::Status twice = Tiles(kCloudId, {0, 0}, &tiles);
  EXPECT_EQ(twice.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(twice.error_message().find("tiles[1]: tile 0 is named twice"), std::string::npos) << twice.error_message();
  const grpc::Status unknown = Tiles(kCloudId, {100000}, &tiles);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(unknown.error_message().find("tiles[0]: tile 100000 of a view with"), std::string::npos);
  std::vector<uint32_t> many(257);
  for (uint32_t i = 0; i < many.size(); ++i) many[i] = i;
  EXPECT_EQ(Tiles(kCloudId, many, &tiles).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(tiles.empty());
}

TEST_F(ViewServiceTest, OtherOwnersKindsAndBrokenFilesAreRefused) {
  AddDataset("ds_00000000000000000000000000000002", FloorPly(20), storage::DatasetKind::kPointCloud, "tok_someone");
  AddDataset("ds_00000000000000000000000000000003", "name,od\nNPS 4,0.1143\n", storage::DatasetKind::kPipeCatalog);
  AddDataset("ds_00000000000000000000000000000004", "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                                                     "property float x\nproperty float y\nproperty float z\nend_header\n"
                                                     "short");
  v1::ViewIndex index;
  // Another token's dataset looks like no dataset (ids cannot be probed).
  EXPECT_EQ(Index("ds_00000000000000000000000000000002", &index).error_code(), grpc::StatusCode::NOT_FOUND);
  const grpc::Status catalog = Index("ds_00000000000000000000000000000003", &index);
  EXPECT_EQ(catalog.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(catalog.error_message().find("not a point cloud"), std::string::npos) << catalog.error_message();
  const grpc::Status broken = Index("ds_00000000000000000000000000000004", &index);
  EXPECT_EQ(broken.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << broken.error_message();
  EXPECT_NE(broken.error_message().find("dataset ds_00000000000000000000000000000004 (scan.ply)"), std::string::npos)
      << broken.error_message();
  EXPECT_NE(broken.error_message().find("byte"), std::string::npos) << broken.error_message();
}

}  // namespace
}  // namespace asbuilt::views
