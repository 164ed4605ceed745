// IMU-3000 DMP memory access through BANK_SEL (0x37), MEM_START_ADDR (0x38) and MEM_R_W (0x39)
// (register addresses: RM-IMU-3000A-00 section 2 map, the MPL's MPU-3000 mpuregs.h and Linux
// mpu3050-core.c agree). The access patterns modelled are those of the public drivers:
//
// - Linux mpu3050_read_mem(): write BANK_SEL, write MEM_START_ADDR, then one bulk read of n
//   bytes at MEM_R_W; mpu3050_hw_init() reads the 8 OTP bytes with BANK_SEL = MEM_PRFTCH (b5) |
//   MEM_USER_BANK (b4) | MPU3050_MEM_OTP_BANK_0 (4).
// - InvenSense MPL mlsl.c mpu_memory_read()/mpu_memory_write(): BANK_SEL = address >> 8,
//   MEM_START_ADDR = address & 0xFF, then a burst at MEM_R_W (read, or write of the data bytes);
//   inv_serial_read_mem()/inv_serial_write_mem() refuse an access that crosses a 256-byte bank
//   (MPU_MEM_BANK_SIZE) and give each chunk its own start address. mldl_cfg.c
//   MLDLGetSiliconRev() reads OTP bank 0, address 6, bits 7:2.
//
// So MEM_R_W is a data port: the register pointer stays at 0x39 during a burst (as FIFO_R,
// PS 10.14), and each byte moves the memory address by one inside the selected bank. What the
// model assumes beyond that (UNCONFIRMED, imu3000-facts.md items 39-42): MEM_START_ADDR reads
// back the running address; at the end of a bank the address wraps to 0 of the same bank
// (reported: the MPL never does it); banks 0-3 are RAM, bank 4 the OTP whose bytes past 7 read
// 0; PRFTCH and CFG_USER_BANK are stored without effect; banks 5-15 are not modelled.
#include <fmt/format.h>

#include "imu3000.hpp"

namespace emu::chips {

using sc_core::sc_time;
using namespace imu3000_reg;

namespace {
constexpr std::uint8_t kBankMask = 0x0F;  // MPL mpu3050.h BITS_MEM_SEL; linux "bits 8-11 select memory bank"
constexpr unsigned kOtpBank = 4;          // linux MPU3050_MEM_OTP_BANK_0, MPL MPU_MEM_OTP_BANK_0
constexpr unsigned kRamBanks = 4;         // MPU_MEM_RAM_BANK_0..3
// mem_reported_ bits: one finding of each kind per transaction.
constexpr unsigned kWrap = 1, kOtpWrite = 2, kUnmodelled = 4;
}  // namespace

void Imu3000::mem_report_once(unsigned bit, const sc_time& t, const std::string& code, const std::string& msg) {
    if (mem_reported_ & bit) return;
    mem_reported_ |= bit;
    report(t, Severity::warning, code, msg);
}

// One byte done: the address moves on inside the bank. Passing 0xFF only arms the finding: a
// burst that ends on the last byte of a bank is correct use.
void Imu3000::mem_advance(const sc_time&) {
    const std::uint8_t a = regs_[MEM_START_ADDR];
    if (a == 0xFF) mem_wrapped_ = true;
    regs_[MEM_START_ADDR] = static_cast<std::uint8_t>(a + 1);
}

// A byte accessed after the address wrapped (without a new BANK_SEL / MEM_START_ADDR).
void Imu3000::mem_check_wrap(const sc_time& t) {
    if (!mem_wrapped_) return;
    mem_report_once(kWrap, t, "mem-bank-wrap",
                    fmt::format("a MEM_R_W access went past the end of memory bank {} (256 bytes): the address "
                                "wraps to 0 of the same bank (assumed). Split the access at the bank boundary "
                                "and set BANK_SEL/MEM_START_ADDR for each part, as the MPL's "
                                "inv_serial_read_mem/inv_serial_write_mem do",
                                regs_[BANK_SEL] & kBankMask));
}

std::uint8_t Imu3000::mem_read(const sc_time& t, bool side_effects) {
    const unsigned bank = regs_[BANK_SEL] & kBankMask;
    const std::uint8_t a = regs_[MEM_START_ADDR];
    std::uint8_t v = 0;
    if (side_effects) mem_check_wrap(t);
    if (bank < kRamBanks) {
        v = dmp_ram_[bank][a];
    } else if (bank == kOtpBank) {
        v = a < cfg_.otp.size() ? cfg_.otp[a] : 0x00;
    } else if (side_effects) {
        mem_report_once(kUnmodelled, t, "mem-bank-unmodelled",
                        fmt::format("MEM_R_W read from memory bank {} (BANK_SEL 0x{:02X}): only RAM banks 0-3 "
                                    "and the OTP bank 4 are known (linux mpu3050, MPL); returns 0x00",
                                    bank, regs_[BANK_SEL]));
    }
    if (side_effects) mem_advance(t);
    return v;
}

void Imu3000::mem_write(std::uint8_t b, const sc_time& t) {
    const unsigned bank = regs_[BANK_SEL] & kBankMask;
    const std::uint8_t a = regs_[MEM_START_ADDR];
    mem_check_wrap(t);
    if (bank < kRamBanks) {
        dmp_ram_[bank][a] = b;
    } else if (bank == kOtpBank) {
        mem_report_once(kOtpWrite, t, "otp-write",
                        fmt::format("MEM_R_W write of 0x{:02X} to the OTP bank (BANK_SEL 0x{:02X}, address 0x{:02X}): "
                                    "one-time-programmable memory is read-only here; ignored",
                                    b, regs_[BANK_SEL], a));
    } else {
        mem_report_once(kUnmodelled, t, "mem-bank-unmodelled",
                        fmt::format("MEM_R_W write to memory bank {} (BANK_SEL 0x{:02X}): only RAM banks 0-3 and "
                                    "the OTP bank 4 are known (linux mpu3050, MPL); ignored",
                                    bank, regs_[BANK_SEL]));
    }
    mem_advance(t);
}

}  // namespace emu::chips
