//! The object types of Radiance 6 (the `ofun` table of `otypes.h`) and their classes.

use std::fmt;

macro_rules! object_types {
    ($( $variant:ident = $name:literal, $flags:expr; )*) => {
        /// Every primitive and modifier type Radiance 6 knows, by its scene-file name.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ObjType { $( $variant, )* }

        impl ObjType {
            /// All types, in Radiance's `otypes.h` order.
            pub const ALL: &'static [ObjType] = &[ $( ObjType::$variant, )* ];

            /// The name as written in a scene file (`polygon`, `BRTDfunc` ...).
            pub fn name(self) -> &'static str {
                match self { $( ObjType::$variant => $name, )* }
            }

            /// Look a type up by its scene-file name (case-sensitive, as Radiance's `otype()`).
            pub fn from_name(name: &str) -> Option<ObjType> {
                match name { $( $name => Some(ObjType::$variant), )* _ => None }
            }

            fn flags(self) -> u32 {
                match self { $( ObjType::$variant => $flags, )* }
            }
        }
    };
}

const T_S: u32 = 0o1;
const T_M: u32 = 0o2;
const T_P: u32 = 0o4;
const T_T: u32 = 0o10;
const T_X: u32 = 0o20;
const T_V: u32 = 0o40;
const T_L: u32 = 0o100;
const T_LV: u32 = 0o200;
const T_F: u32 = 0o400;
const T_D: u32 = 0o1000;
const T_I: u32 = 0o2000;
const T_E: u32 = 0o4000;
/// Radiance 6.0a initotypes.c's T_OPAQUE (a reliable shadow blocker, srcobstr.c).
const T_O: u32 = 0o10000;

object_types! {
    Polygon = "polygon", T_S;
    Cone = "cone", T_S;
    Sphere = "sphere", T_S;
    Texfunc = "texfunc", T_T | T_F;
    Ring = "ring", T_S;
    Cylinder = "cylinder", T_S;
    Instance = "instance", T_V;
    Cup = "cup", T_S;
    Bubble = "bubble", T_S;
    Tube = "tube", T_S;
    Mesh = "mesh", T_V;
    Alias = "alias", 0;
    Plastic = "plastic", T_M | T_O;
    Metal = "metal", T_M | T_O;
    Glass = "glass", T_M;
    Trans = "trans", T_M;
    Dielectric = "dielectric", T_M;
    Plastic2 = "plastic2", T_M | T_F | T_O;
    Metal2 = "metal2", T_M | T_F | T_O;
    Trans2 = "trans2", T_M | T_F;
    Interface = "interface", T_M;
    Plasfunc = "plasfunc", T_M | T_F | T_O;
    Metfunc = "metfunc", T_M | T_F | T_O;
    Brightfunc = "brightfunc", T_P | T_F;
    Brightdata = "brightdata", T_P | T_D;
    Brighttext = "brighttext", T_P | T_E;
    Colorpict = "colorpict", T_P | T_I;
    Glow = "glow", T_M | T_L;
    Source = "source", T_S;
    Light = "light", T_M | T_L | T_O;
    Illum = "illum", T_M | T_L;
    Spotlight = "spotlight", T_M | T_L | T_O;
    Mist = "mist", T_M;
    Mirror = "mirror", T_M | T_LV;
    Transfunc = "transfunc", T_M | T_F | T_O;
    BrtdFunc = "BRTDfunc", T_M | T_F;
    Bsdf = "BSDF", T_M | T_D;
    ABsdf = "aBSDF", T_M | T_D;
    Plasdata = "plasdata", T_M | T_D | T_O;
    Metdata = "metdata", T_M | T_D | T_O;
    Transdata = "transdata", T_M | T_D | T_O;
    Colorfunc = "colorfunc", T_P | T_F;
    Antimatter = "antimatter", T_M;
    Colordata = "colordata", T_P | T_D;
    Colortext = "colortext", T_P | T_E;
    Texdata = "texdata", T_T | T_D;
    Mixfunc = "mixfunc", T_X | T_F;
    Mixdata = "mixdata", T_X | T_D;
    Mixtext = "mixtext", T_X | T_E;
    Mixpict = "mixpict", T_X | T_I;
    Prism1 = "prism1", T_M | T_F | T_LV;
    Prism2 = "prism2", T_M | T_F | T_LV;
    Ashik2 = "ashik2", T_M | T_F | T_O;
}

impl ObjType {
    /// A geometric surface (polygon, sphere, cone ...).
    pub fn is_surface(self) -> bool {
        self.flags() & T_S != 0
    }
    /// An octree or mesh instance.
    pub fn is_volume(self) -> bool {
        self.flags() & T_V != 0
    }
    /// Anything that can modify another primitive (material, pattern, texture, mixture, alias).
    pub fn is_modifier(self) -> bool {
        self.flags() & (T_S | T_V) == 0
    }
    pub fn is_material(self) -> bool {
        self.flags() & T_M != 0
    }
    pub fn is_pattern(self) -> bool {
        self.flags() & T_P != 0
    }
    pub fn is_texture(self) -> bool {
        self.flags() & T_T != 0
    }
    pub fn is_mixture(self) -> bool {
        self.flags() & T_X != 0
    }
    /// A light-source material (light, glow, illum, spotlight).
    pub fn is_light(self) -> bool {
        self.flags() & T_L != 0
    }
    /// A virtual-source material (mirror, prism1, prism2).
    pub fn is_virtual_light(self) -> bool {
        self.flags() & T_LV != 0
    }
    /// Types whose string arguments name a function file (and may end with a transform).
    pub fn has_function(self) -> bool {
        self.flags() & (T_F | T_D | T_I) != 0
    }
    /// Types that read a data file or picture.
    pub fn has_data(self) -> bool {
        self.flags() & (T_D | T_I) != 0
    }
    /// Text patterns and mixtures.
    pub fn has_text(self) -> bool {
        self.flags() & T_E != 0
    }
    /// Materials 6.0a counts on to block light wherever they are hit (initotypes.c
    /// T_OPAQUE: the shadow cache of srcobstr.c keeps only these as obstructors).
    pub fn is_opaque(self) -> bool {
        self.flags() & T_O != 0
    }
    /// Types whose hit is evaluated through the transform of the void-modifier instances
    /// it was placed by (Radiance's r->rox): the function, data and picture types take it
    /// into their function space (func.c setfunc(), t_func.c, t_data.c, m_direct.c,
    /// m_bsdf.c), text into its coordinates (text.c do_text()).
    pub fn sees_instance_transform(self) -> bool {
        self.has_function() || self.has_text()
    }
}

impl fmt::Display for ObjType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radiance_6_has_53_types_and_names_round_trip() {
        // NUMOTYPE in Radiance 6 otypes.h is 53.
        assert_eq!(ObjType::ALL.len(), 53);
        for &t in ObjType::ALL {
            assert_eq!(ObjType::from_name(t.name()), Some(t));
        }
        assert_eq!(ObjType::from_name("Plastic"), None);
    }

    #[test]
    fn classes_follow_otypes_flags() {
        assert!(ObjType::Polygon.is_surface());
        assert!(ObjType::Instance.is_volume() && !ObjType::Instance.is_modifier());
        assert!(ObjType::Alias.is_modifier());
        assert!(ObjType::Mirror.is_virtual_light() && ObjType::Mirror.is_material());
        assert!(ObjType::Colorpict.has_data() && ObjType::Colorpict.has_function());
        assert!(ObjType::Mixtext.has_text() && ObjType::Mixtext.is_mixture());
    }

    #[test]
    fn opaque_types_are_those_of_initotypes() {
        // the 13 types 6.0a's initotypes.c marks T_OPAQUE, by name
        let opaque: Vec<&str> = ObjType::ALL
            .iter()
            .filter(|t| t.is_opaque())
            .map(|t| t.name())
            .collect();
        assert_eq!(
            opaque,
            [
                "plastic",
                "metal",
                "plastic2",
                "metal2",
                "plasfunc",
                "metfunc",
                "light",
                "spotlight",
                "transfunc",
                "plasdata",
                "metdata",
                "transdata",
                "ashik2"
            ]
        );
    }

    #[test]
    fn instance_transform_reaches_function_data_and_text_types() {
        // the 23 getfunc() users, BSDF and aBSDF (m_bsdf.c), and the three text types
        let seeing = ObjType::ALL
            .iter()
            .filter(|t| t.sees_instance_transform())
            .count();
        assert_eq!(seeing, 28);
        for t in [
            ObjType::Texfunc,
            ObjType::Bsdf,
            ObjType::Mixtext,
            ObjType::Prism2,
        ] {
            assert!(t.sees_instance_transform(), "{t}");
        }
        for t in [
            ObjType::Plastic,
            ObjType::Mist,
            ObjType::Mirror,
            ObjType::Alias,
        ] {
            assert!(!t.sees_instance_transform(), "{t}");
        }
    }
}
