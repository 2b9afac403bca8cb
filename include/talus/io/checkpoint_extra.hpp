#pragma once
// The caller's named records stored in a checkpoint beside the simulation (random-number state,
// output offsets, run parameters), typed as io::archive records.

#include <talus/core/error.hpp>
#include <talus/io/archive.hpp>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace talus::io {

/// Named records the caller stores beside the simulation (exact bytes, typed like archive records:
/// double, int32/64, uint8/16/32/64, strings).
class checkpoint_extra {
public:
    template <class T>
    void put(const std::string& name, const std::vector<T>& values) {
        check_name(name);
        entries_[name] = {detail::archive_type_code<T>(),
                          std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T))};
    }
    template <class T>
        requires std::is_arithmetic_v<T>
    void put(const std::string& name, T value) {
        put(name, std::vector<T>{value});
    }
    void put(const std::string& name, const std::string& text) {
        put(name, std::vector<std::uint8_t>(text.begin(), text.end()));
    }

    bool contains(const std::string& name) const { return entries_.count(name) != 0; }
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& [name, entry] : entries_) out.push_back(name);
        return out;
    }
    template <class T>
    std::vector<T> get_vector(const std::string& name) const {
        const entry& e = find(name, detail::archive_type_code<T>());
        std::vector<T> values(e.bytes.size() / sizeof(T));
        if (!values.empty()) std::memcpy(values.data(), e.bytes.data(), e.bytes.size());
        return values;
    }
    template <class T>
    T get(const std::string& name) const {
        const auto values = get_vector<T>(name);
        if (values.size() != 1)
            throw invalid_parameter("checkpoint record '" + name + "'",
                                    "holds " + std::to_string(values.size()) + " values, expected 1");
        return values[0];
    }
    std::string get_string(const std::string& name) const {
        const auto chars = get_vector<std::uint8_t>(name);
        return std::string(chars.begin(), chars.end());
    }

    /// Stores every entry as "extra.<name>" plus an index (for the archive writer).
    void write_to(archive_writer& w) const {
        std::string index;
        std::vector<std::uint8_t> types;
        for (const auto& [name, e] : entries_) {
            index += name;
            index += '\n';
            types.push_back(e.type);
            dispatch(e.type, [&]<class T>(T*) {
                std::vector<T> values(e.bytes.size() / sizeof(T));
                if (!values.empty()) std::memcpy(values.data(), e.bytes.data(), e.bytes.size());
                w.put("extra." + name, std::span<const T>(values));
            });
        }
        w.put("extra.index", index);
        w.put("extra.types", types);
    }
    /// The entries stored by write_to.
    static checkpoint_extra read_from(const archive_reader& r) {
        checkpoint_extra out;
        const std::string index = r.get_string("extra.index");
        const auto types = r.get_vector<std::uint8_t>("extra.types");
        std::size_t begin = 0, k = 0;
        for (std::size_t end; (end = index.find('\n', begin)) != std::string::npos; begin = end + 1, ++k) {
            const std::string name = index.substr(begin, end - begin);
            if (k >= types.size()) throw invalid_parameter("checkpoint record 'extra.types'", "shorter than the index");
            out.dispatch(types[k], [&]<class T>(T*) { out.put(name, r.get_vector<T>("extra." + name)); });
        }
        if (k != types.size()) throw invalid_parameter("checkpoint record 'extra.types'", "longer than the index");
        return out;
    }

private:
    struct entry {
        std::uint8_t type;
        std::string bytes;
    };
    static void check_name(const std::string& name) {
        if (name.empty() || name.find('\n') != std::string::npos)
            throw invalid_parameter("checkpoint record name", "must be non-empty and without newlines");
    }
    const entry& find(const std::string& name, std::uint8_t type) const {
        const auto it = entries_.find(name);
        if (it == entries_.end()) throw invalid_parameter("checkpoint record '" + name + "'", "is missing");
        if (it->second.type != type)
            throw invalid_parameter("checkpoint record '" + name + "'",
                                    std::string("holds ") + detail::archive_type_name(it->second.type) + ", expected " +
                                        detail::archive_type_name(type));
        return it->second;
    }
    template <class F>
    static void dispatch(std::uint8_t type, F&& f) {
        switch (type) {
            case 1:
                f(static_cast<double*>(nullptr));
                break;
            case 2:
                f(static_cast<std::int64_t*>(nullptr));
                break;
            case 3:
                f(static_cast<std::uint64_t*>(nullptr));
                break;
            case 4:
                f(static_cast<std::uint32_t*>(nullptr));
                break;
            case 5:
                f(static_cast<std::uint16_t*>(nullptr));
                break;
            case 6:
                f(static_cast<std::uint8_t*>(nullptr));
                break;
            case 7:
                f(static_cast<std::int32_t*>(nullptr));
                break;
            default:
                throw invalid_parameter("checkpoint extra record", "unknown type code " + std::to_string(type));
        }
    }
    std::map<std::string, entry> entries_;
};

}  // namespace talus::io
