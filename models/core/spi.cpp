#include "spi.hpp"

namespace emu {

void SpiBus::add_target(SpiTarget* target, Net* cs) {
    slots_.push_back({target, cs});
    cs->listen([target](int level, const sc_core::sc_time& t) {
        if (level == 0) target->spi_select(t);
        else target->spi_deselect(t);
    });
}

std::uint8_t SpiBus::exchange(std::uint8_t mosi, bool mosi_connected, bool miso_connected,
                              const sc_core::sc_time& t, int& selected_count) {
    selected_count = 0;
    ++bytes_;
    std::uint8_t miso = 0xFF;
    for (auto& s : slots_) {
        if (s.cs->level() != 0) continue;
        ++selected_count;
        if (mode_ >= 0 && !s.target->spi_supports_mode(mode_))
            violation(t, "mode", [&] {
                return s.target->spi_name() + ": clocked in SPI mode " + std::to_string(mode_) +
                       ", which it does not sample in: it reads every bit at the wrong edge";
            });
        if (sck_hz_ > s.target->spi_max_clock_hz())
            violation(t, "clock-too-fast", [&] {
                return s.target->spi_name() + ": SCK " + std::to_string(sck_hz_ / 1e6) + " MHz is above the " +
                       std::to_string(s.target->spi_max_clock_hz() / 1e6) + " MHz it accepts for this command";
            });
        // With SDO not reaching MOSI the target clocks in whatever the idle line shows.
        const std::uint8_t out = s.target->spi_exchange(mosi_connected ? mosi : 0xFF, t);
        miso &= out;  // two selected targets fight on MISO; the low bits win
    }
    if (selected_count > 1)
        violation(t, "contention", [&] {
            return name_ + ": " + std::to_string(selected_count) + " targets selected at once: their MISO outputs fight";
        });
    return miso_connected ? miso : 0xFF;
}

SpiTarget* SpiBus::sole_clean_target() const {
    SpiTarget* found = nullptr;
    for (const auto& s : slots_) {
        if (s.cs->level() != 0) continue;
        if (found) return nullptr;  // contention: exchange() counts a violation per byte
        found = s.target;
    }
    if (!found) return nullptr;
    // The same checks as exchange(): a byte that would count a violation is not repeated.
    if (mode_ >= 0 && !found->spi_supports_mode(mode_)) return nullptr;
    if (sck_hz_ > found->spi_max_clock_hz()) return nullptr;
    return found;
}

void SpiBus::violation(const sc_core::sc_time& t, const char* code, const std::function<std::string()>& what) {
    ++violation_count_;
    // Formatted only while kept: a misconfigured 8 MiB read violates at every byte.
    if (violations_.size() < 100) violations_.push_back({t, code, what()});
}

}  // namespace emu
