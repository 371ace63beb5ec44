//! Flash a firmware image occupies, from its ELF section headers (what `size -A` prints).

use object::read::elf::ElfFile32;
use object::{LittleEndian, Object, ObjectSection};

/// The sections of an image that are programmed into flash, bytes.
#[derive(Debug, Default, PartialEq)]
pub struct Flash {
    /// `.vector_table`.
    pub vector_table: u64,
    /// `.text`, the code.
    pub text: u64,
    /// `.rodata`, the constants.
    pub rodata: u64,
    /// `.data`'s initial values.
    pub data: u64,
}

impl Flash {
    /// `.text + .rodata`, the figure the issue asks for.
    pub fn text_rodata(&self) -> u64 {
        self.text + self.rodata
    }
    /// Everything programmed: vector table, code, constants and `.data`'s initial values.
    pub fn total(&self) -> u64 {
        self.vector_table + self.text + self.rodata + self.data
    }
}

/// The flash of the 32-bit little-endian ELF image at `path`.
pub fn flash_of(path: &str) -> Result<Flash, String> {
    let elf = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    flash_in(&elf).ok_or_else(|| format!("{path}: not a 32-bit little-endian ELF"))
}

fn flash_in(elf: &[u8]) -> Option<Flash> {
    let file = ElfFile32::<LittleEndian>::parse(elf).ok()?;
    let mut flash = Flash::default();
    for section in file.sections() {
        let size = match section.name().ok()? {
            ".vector_table" => &mut flash.vector_table,
            ".text" => &mut flash.text,
            ".rodata" => &mut flash.rodata,
            ".data" => &mut flash.data,
            _ => continue,
        };
        *size = section.size();
    }
    Some(flash)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 32-bit little-endian ARM ELF with section headers only: `sections` (name and size),
    /// then the section name table. No section's contents are there, as none is read.
    fn elf32(sections: &[(&str, u32)]) -> Vec<u8> {
        const EHSIZE: u32 = 52;
        const SHENTSIZE: u32 = 40;
        let mut names = vec![0u8];
        let mut name_at = Vec::new();
        for (name, _) in sections.iter().copied().chain([(".shstrtab", 0)]) {
            name_at.push(names.len() as u32);
            names.extend(name.bytes().chain([0]));
        }
        let shoff = (EHSIZE + names.len() as u32).next_multiple_of(4);
        let shnum = sections.len() as u16 + 2;
        let u16s = |v: &[u16]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<_>>();
        let u32s = |v: &[u32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<_>>();
        let mut elf = b"\x7fELF\x01\x01\x01\0\0\0\0\0\0\0\0\0".to_vec();
        elf.extend(u16s(&[2, 40])); // executable, ARM
        elf.extend(u32s(&[1, 0, 0, shoff, 0x0500_0400]));
        elf.extend(u16s(&[
            EHSIZE as u16,
            32,
            0,
            SHENTSIZE as u16,
            shnum,
            shnum - 1,
        ]));
        elf.extend(&names);
        elf.resize(shoff as usize, 0);
        elf.extend([0; SHENTSIZE as usize]); // the null section
        for ((_, size), name) in sections.iter().zip(&name_at) {
            // name, PROGBITS, ALLOC, address, offset, size, link, info, align, entry size
            elf.extend(u32s(&[*name, 1, 2, 0x0800_0000, 0, *size, 0, 0, 4, 0]));
        }
        let table = name_at.last().copied().unwrap_or(0);
        elf.extend(u32s(&[
            table,
            3,
            0,
            0,
            EHSIZE,
            names.len() as u32,
            0,
            0,
            1,
            0,
        ]));
        elf
    }

    #[test]
    fn the_flash_sections_are_read_and_the_rest_ignored() {
        let elf = elf32(&[
            (".vector_table", 1024),
            (".text", 29668),
            (".rodata", 636),
            (".data", 8),
            (".bss", 4096),
            (".uninit", 2048),
        ]);
        let flash = flash_in(&elf).expect("a 32-bit little-endian ELF");
        let want = Flash {
            vector_table: 1024,
            text: 29668,
            rodata: 636,
            data: 8,
        };
        assert_eq!(flash, want);
        assert_eq!((flash.text_rodata(), flash.total()), (30304, 31336));
    }

    #[test]
    fn anything_but_a_32_bit_little_endian_elf_is_refused() {
        let mut elf = elf32(&[(".text", 4)]);
        assert!(flash_in(&elf).is_some());
        elf[5] = 2; // big-endian
        assert_eq!(flash_in(&elf), None);
        elf[5] = 1;
        elf[4] = 2; // 64-bit
        assert_eq!(flash_in(&elf), None);
        assert_eq!(flash_in(b"not an elf"), None);
        let path = std::env::temp_dir().join("trowel-host-elf-test.txt");
        std::fs::write(&path, "not an elf").unwrap();
        let path = path.to_str().unwrap();
        assert_eq!(
            flash_of(path),
            Err(format!("{path}: not a 32-bit little-endian ELF"))
        );
    }
}
