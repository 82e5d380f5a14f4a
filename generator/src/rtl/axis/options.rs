//! The rotation wrapper's stream options (`--axis-flow`, `--aclken`, `--tlast`, `--tuser-bits`):
//! what [`AxisOptions`] holds, how it names a package, and the choices that do not go together.

use anyhow::Result;

use crate::rtl::interface::{Interface, EXTRA_LATENCY};

/// How the output stream treats a result that the slave does not take.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Flow {
    /// Backpressure: m_axis_tready, a skid buffer, and a result that cannot leave stops the
    /// core.
    #[default]
    Blocking,
    /// No m_axis_tready: a result is on m_axis_tvalid for one enabled clock and the slave must
    /// take it; no skid buffer. A core that takes a vector per clock has no s_axis_tready
    /// either.
    NonBlocking,
}

golden::str_enum!(Flow { Blocking = "blocking", NonBlocking = "non-blocking" });

/// The rotation wrapper's options beyond valid, ready and data. The default is the plain
/// blocking wrapper.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct AxisOptions {
    pub flow: Flow,
    /// An `aclken` input: the wrapper and the core move, and beats transfer, only on the edges
    /// of aclk with aclken high (aresetn acts whatever it is).
    pub aclken: bool,
    /// `s_axis_tlast` in, `m_axis_tlast` out: a vector's TLAST leaves with its result.
    pub tlast: bool,
    /// Bits of user sideband, the high bits of `s_axis_tuser` and of `m_axis_tuser` (above
    /// iters and above err), carried with the vector to its result.
    pub user_bits: u32,
}

/// The widest user sideband the wrapper carries.
pub const MAX_USER_BITS: u32 = 64;

impl AxisOptions {
    /// The sideband bits that travel with a vector: TLAST (lowest) and the user bits.
    pub fn side_bits(&self) -> u32 {
        u32::from(self.tlast) + self.user_bits
    }

    /// The cycles of latency the wrapper adds to its core: the skid buffer's output register,
    /// none without backpressure (the outputs are the core's registers).
    pub fn extra_latency(&self) -> u32 {
        match self.flow {
            Flow::Blocking => EXTRA_LATENCY,
            Flow::NonBlocking => 0,
        }
    }

    /// The suffix of default package names beside the interface's `_axis`: `_nb`, `_ken`,
    /// `_last`, `_u<bits>` for what differs from the default.
    pub fn name_suffix(&self) -> String {
        let mut s = String::new();
        if self.flow == Flow::NonBlocking {
            s.push_str("_nb");
        }
        if self.aclken {
            s.push_str("_ken");
        }
        if self.tlast {
            s.push_str("_last");
        }
        if self.user_bits > 0 {
            s.push_str(&format!("_u{}", self.user_bits));
        }
        s
    }

    /// The options for the header's parameter list (only the ones that differ from the
    /// default, so that a plain wrapper's header is what it was).
    pub fn parameters(&self) -> Vec<(&'static str, String)> {
        let mut p = Vec::new();
        if *self != AxisOptions::default() {
            p.push(("axis_flow", self.flow.name().to_string()));
            p.push(("aclken", self.aclken.to_string()));
            p.push(("tlast", self.tlast.to_string()));
            p.push(("tuser_bits", self.user_bits.to_string()));
        }
        p
    }

    /// The options are for an AXI4-Stream package, and the user sideband fits.
    pub fn check(&self, interface: Interface) -> Result<()> {
        if interface != Interface::Axis {
            let flag = if self.flow != Flow::Blocking {
                Some("axis-flow")
            } else if self.aclken {
                Some("aclken")
            } else if self.tlast {
                Some("tlast")
            } else if self.user_bits > 0 {
                Some("tuser-bits")
            } else {
                None
            };
            if let Some(flag) = flag {
                anyhow::bail!("invalid parameter `{flag}`: an AXI4-Stream option, for --interface axis only");
            }
        }
        anyhow::ensure!(self.user_bits <= MAX_USER_BITS, "invalid parameter `tuser-bits`: {} (0 to {MAX_USER_BITS})", self.user_bits);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plain_wrapper_has_no_suffix_and_no_extra_parameters() {
        let d = AxisOptions::default();
        assert_eq!(d.name_suffix(), "");
        assert!(d.parameters().is_empty());
        assert_eq!(d.extra_latency(), EXTRA_LATENCY);
        assert_eq!(d.side_bits(), 0);
    }

    #[test]
    fn every_option_names_itself_in_the_error_without_the_stream_interface() {
        let cases = [
            (AxisOptions { flow: Flow::NonBlocking, ..Default::default() }, "axis-flow"),
            (AxisOptions { aclken: true, ..Default::default() }, "aclken"),
            (AxisOptions { tlast: true, ..Default::default() }, "tlast"),
            (AxisOptions { user_bits: 3, ..Default::default() }, "tuser-bits"),
        ];
        for (o, flag) in cases {
            let e = o.check(Interface::Ce).unwrap_err().to_string();
            assert!(e.contains(&format!("`{flag}`")), "{e}");
            o.check(Interface::Axis).unwrap();
        }
        let wide = AxisOptions { user_bits: MAX_USER_BITS + 1, ..Default::default() };
        assert!(wide.check(Interface::Axis).unwrap_err().to_string().contains("`tuser-bits`"));
    }

    #[test]
    fn the_suffix_names_every_option_that_differs() {
        let o = AxisOptions { flow: Flow::NonBlocking, aclken: true, tlast: true, user_bits: 5 };
        assert_eq!(o.name_suffix(), "_nb_ken_last_u5");
        assert_eq!(o.side_bits(), 6);
        assert_eq!(o.extra_latency(), 0);
        assert_eq!(o.parameters().len(), 4);
    }
}
