#include "record/h5_results.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <span>
#include <stdexcept>

#include "record/h5_chunk_codec.hpp"
#include "sim/engine/model.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

namespace {

// Samples per chunk: about 1 MiB of the widest series, whole samples, at most 1024.
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
constexpr int kMaxChunkSamples = 1024;
// Blocks handed to the writer and not yet written: what the simulation may run ahead by.
constexpr std::size_t kBlocksInFlight = 2;
// The pipeline every reader decodes: the byte shuffle, then zlib (the level is a writer's
// choice; record/h5_chunk_codec.hpp writes the chunks, level 1 or stored per byte plane).
constexpr unsigned kDeflateLevel = 1;

void check(herr_t status, const std::string& what) {
    if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

hid_t check_id(hid_t id, const std::string& what) {
    if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
    return id;
}

// A variable-length UTF-8 string type (closed by the caller).
hid_t string_type() {
    const hid_t t = check_id(H5Tcopy(H5T_C_S1), "a string type");
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

void string_attribute(hid_t on, const char* name, const std::string& value) {
    const hid_t type = string_type(), space = H5Screate(H5S_SCALAR);
    const hid_t attr = check_id(H5Acreate2(on, name, type, space, H5P_DEFAULT, H5P_DEFAULT),
                                std::string("attribute ") + name);
    const char* text = value.c_str();
    const herr_t status = H5Awrite(attr, type, &text);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
    check(status, std::string("writing attribute ") + name);
}

bool leader(const SampleSeries& s) {
    return s.scope == SeriesScope::leader;
}

}  // namespace

struct H5Results::File {
    hid_t file = -1, t = -1;
    std::vector<hid_t> sets;   // one per selected series
    std::vector<hsize_t> row;  // per series: the dims of one sample ({F, w} or {w})
    hsize_t written = 0;
    std::string temporary;
    ~File() {
        for (const hid_t d : sets) H5Dclose(d);
        if (t >= 0) H5Dclose(t);
        if (file >= 0) H5Fclose(file);
    }
};

H5Results::H5Results(std::string path, SeriesSelection selection)
    : path_(std::move(path)), selection_(std::move(selection)) {
    // Follower series need followers: a chunk cannot be 0 wide.
    if (selection_.followers.empty()) {
        std::erase_if(selection_.series, [](const SampleSeries* s) { return !leader(*s); });
    }
}

H5Results::~H5Results() {
    if (writer_.joinable()) {
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            closing_ = true;
        }
        changed_.notify_all();
        writer_.join();
    }
    if (file_) {
        const std::string temporary = file_->temporary;
        file_.reset();
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);  // a run that stopped early leaves nothing
    }
}

void H5Results::begin(const Model& m) {
    model_ = &m;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are thrown, not printed
    const hsize_t followers = selection_.followers.size();
    int widest = 1;
    for (const SampleSeries* s : selection_.series) {
        widest = std::max<int>(widest,
                               s->width * (leader(*s) ? 1 : int(std::max<hsize_t>(1, followers))));
    }
    chunk_samples_ =
        int(std::clamp<std::size_t>(kChunkBytes / (sizeof(float) * widest), 1, kMaxChunkSamples));
    file_ = std::make_unique<File>();
    File& f = *file_;
    f.temporary = path_ + ".part";
    // The 1.8 format keeps attributes beyond 64 KiB (a large fleet's mission) in dense storage.
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    // No creation times in the objects: the same run writes the same bytes.
    const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_obj_track_times(fcpl, false);
    f.file = H5Fcreate(f.temporary.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
    H5Pclose(fcpl);
    H5Pclose(fapl);
    check_id(f.file, "creating " + f.temporary);
    string_attribute(f.file, "mission", mission_to_json(m.mission).dump());
    string_attribute(f.file, "layout",
                     "each series [sample, follower, component] (the leader's [sample, "
                     "component]); t [sample] in s; vehicles: the followers' names");

    {  // the followers' names, in the order of the follower axis
        const hid_t type = string_type();
        const hsize_t dims[1] = {followers};
        const hid_t space = H5Screate_simple(1, dims, nullptr);
        const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_obj_track_times(dcpl, false);
        const hid_t set =
            check_id(H5Dcreate2(f.file, "vehicles", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                     "dataset vehicles");
        H5Pclose(dcpl);
        std::vector<const char*> names;
        for (const int i : selection_.followers) {
            names.push_back(m.mission.vehicles.followers[static_cast<std::size_t>(i)].name.c_str());
        }
        const herr_t status =
            followers == 0 ? 0 : H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, names.data());
        H5Dclose(set);
        H5Sclose(space);
        H5Tclose(type);
        check(status, "writing vehicles");
    }
    const auto extendible = [&](const char* name, hid_t type, std::vector<hsize_t> row,
                                bool compress) {
        std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{hsize_t(chunk_samples_)};
        for (const hsize_t d : row) dims.push_back(d), max.push_back(d), chunk.push_back(d);
        const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), max.data());
        const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_obj_track_times(dcpl, false);
        H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
        if (compress) {
            H5Pset_shuffle(dcpl);
            H5Pset_deflate(dcpl, kDeflateLevel);
        }
        const hid_t set = H5Dcreate2(f.file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        H5Pclose(dcpl);
        H5Sclose(space);
        return check_id(set, std::string("dataset ") + name);
    };
    f.t = extendible("t", H5T_IEEE_F64LE, {}, false);
    string_attribute(f.t, "units", "s");
    for (const SampleSeries* s : selection_.series) {
        std::vector<hsize_t> row{hsize_t(s->width)};
        if (!leader(*s)) row.insert(row.begin(), followers);
        const hid_t set = extendible(s->name, H5T_IEEE_F32LE, row, true);
        f.sets.push_back(set);
        f.row.push_back(row.size() == 1 ? row[0] : row[0] * row[1]);
        string_attribute(set, "units", s->units);
        std::string components;
        for (int k = 0; k < s->width; ++k) {
            components += (k ? " " : "") + std::string(s->width == 1 ? "value" : kAxisNames[k]);
        }
        string_attribute(set, "components", components);
        string_attribute(set, "doc", s->doc);
        string_attribute(set, "axes",
                         leader(*s) ? "sample component" : "sample follower component");
        if (s->csv != nullptr) string_attribute(set, "csv", s->csv);
    }
    writer_ = std::thread([this] { write_loop(); });
}

void H5Results::add(const SampleRecord& r) {
    if (!filling_) {  // new blocks until the writer hands written ones back
        filling_ = std::make_unique<Block>();
        filling_->values.resize(selection_.series.size());
        for (std::size_t k = 0; k < selection_.series.size(); ++k) {
            filling_->values[k].reserve(std::size_t(chunk_samples_) * file_->row[k]);
        }
    }
    Block& b = *filling_;
    b.t.push_back(r.t);
    const SeriesFrame frame = sample_frame(r, &model_->offsets);
    double values[5];
    for (std::size_t k = 0; k < selection_.series.size(); ++k) {
        const SampleSeries& s = *selection_.series[k];
        std::vector<float>& out = b.values[k];
        const auto put = [&](Eigen::Index i) {
            s.read(frame, i, values);
            for (int c = 0; c < s.width; ++c) out.push_back(static_cast<float>(values[c]));
        };
        if (leader(s)) {
            put(0);
        } else {
            for (const int i : selection_.followers) put(i);
        }
    }
    if (int(b.t.size()) == chunk_samples_) hand_over();
}

void H5Results::hand_over() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() < kBlocksInFlight; });
    queue_.push_back(std::move(filling_));
    if (!spare_.empty()) {
        filling_ = std::move(spare_.back());
        spare_.pop_back();
    }
    changed_.notify_all();
}

void H5Results::write_loop() {
    ChunkEncoder encoder;
    std::vector<float> chunk;  // a last, partial block padded to the chunk's size
    for (;;) {
        std::unique_ptr<Block> block;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] { return closing_ || !queue_.empty(); });
            if (queue_.empty()) return;
            block = std::move(queue_.front());
            queue_.pop_front();
        }
        changed_.notify_all();
        if (error_.empty()) {  // after a failure the rest is dropped, not written
            try {
                write_block(*block, encoder, chunk);
            } catch (const std::exception& e) {
                const std::lock_guard<std::mutex> lock(mutex_);
                error_ = e.what();
            }
        }
        block->t.clear();
        for (std::vector<float>& v : block->values) v.clear();
        const std::lock_guard<std::mutex> lock(mutex_);
        spare_.push_back(std::move(block));
    }
}

// A block starts at a chunk's first sample: each series' block is one chunk, written as is.
void H5Results::write_block(const Block& block, ChunkEncoder& encoder, std::vector<float>& chunk) {
    File& f = *file_;
    const hsize_t n = block.t.size();
    const auto extend = [&](hid_t set, const std::vector<hsize_t>& row) {
        std::vector<hsize_t> size{f.written + n};
        size.insert(size.end(), row.begin(), row.end());
        check(H5Dset_extent(set, size.data()), "extending a dataset");
    };
    {  // t: uncompressed, through the library
        extend(f.t, {});
        hsize_t start[1] = {f.written}, count[1] = {n};
        const hid_t space = H5Dget_space(f.t);
        H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
        const hid_t memory = H5Screate_simple(1, count, nullptr);
        const herr_t status =
            H5Dwrite(f.t, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, block.t.data());
        H5Sclose(memory);
        H5Sclose(space);
        check(status, "writing " + path_);
    }
    for (std::size_t k = 0; k < f.sets.size(); ++k) {
        const SampleSeries& s = *selection_.series[k];
        std::vector<hsize_t> row{hsize_t(s.width)};
        if (!leader(s)) row.insert(row.begin(), hsize_t(selection_.followers.size()));
        extend(f.sets[k], row);
        std::span<const float> values = block.values[k];
        const std::size_t whole = std::size_t(chunk_samples_) * f.row[k];
        if (values.size() < whole) {  // HDF5 stores an edge chunk whole; the rest reads as 0
            chunk.assign(values.begin(), values.end());
            chunk.resize(whole, 0.0f);
            values = chunk;
        }
        const ChunkEncoder::Encoded e = encoder.encode(values);
        std::vector<hsize_t> offset(row.size() + 1, 0);
        offset[0] = f.written;
        check(H5Dwrite_chunk(f.sets[k], H5P_DEFAULT, e.filter_mask, offset.data(), e.bytes.size(),
                             e.bytes.data()),
              "writing " + path_);
    }
    f.written += n;
}

void H5Results::finish() {
    if (!file_) return;
    if (filling_ && !filling_->t.empty()) hand_over();
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        closing_ = true;
    }
    changed_.notify_all();
    writer_.join();
    const std::string temporary = file_->temporary;
    File& f = *file_;
    for (hid_t& d : f.sets) H5Dclose(d), d = -1;
    f.sets.clear();
    H5Dclose(f.t);
    f.t = -1;
    const herr_t closed = H5Fclose(f.file);
    f.file = -1;
    file_.reset();
    if (!error_.empty() || closed < 0) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw std::runtime_error(error_.empty() ? "HDF5: closing " + path_ + " failed" : error_);
    }
    std::filesystem::rename(temporary, path_);
}

}  // namespace shoal
