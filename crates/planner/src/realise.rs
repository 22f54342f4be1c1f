//! From a grasp type to a way of planning it on the hand: two opposed contacts, three contacts
//! round an axis, or a non-prehensile hold.
//!
//! Grasp families (Cutkosky numbers, the node path as a fallback for other taxonomies):
//! power prismatic wraps #1-#5, power circular #10-#11, non-prehensile #15, lateral pinch #16,
//! precision prismatic #6-#9 (the thumb against 4, 3, 2 or 1 fingers), precision circular
//! #12-#14.
//!
//! | hand          | family                          | realised as                             |
//! |---------------|---------------------------------|-----------------------------------------|
//! | parallel jaw  | any prehensile grasp            | two pads on two faces; a wrap or power  |
//! |               |                                 | grasp gets [`WRAP_FORCE_FACTOR`]         |
//! | three-finger  | circular (precision or power),  | three contacts round an axis            |
//! |               | prismatic wraps                 |                                         |
//! | three-finger  | precision prismatic, lateral    | one finger against two, as two pads     |
//! | human         | precision prismatic #6-#9       | thumb pad against 4..1 finger pads      |
//! | human         | lateral pinch #16               | thumb pad against the side of the index |
//! | human         | power (wraps, power circular)   | palm against the fingers 2-5            |
//! | human         | precision circular #12-#14      | three contacts (thumb, index, middle)   |
//! | any           | #15 hook, platform, push        | no squeeze: the support contact         |
//!
//! Human dimensions (engineering judgement, after ANSUR-like averages and the Feix virtual
//! fingers): a pinch opens to at most [`HUMAN_PINCH_OPENING`], a lateral pinch to
//! [`HUMAN_LATERAL_OPENING`], fingertips spread round a disk or ball to the hand span
//! [`HUMAN_SPREAD_OPENING`]; pads are the hand's `pad` (about 15 x 20 mm); a palm-opposition
//! grasp presses the palm against four fingers, a pad of four finger widths by the pad's length,
//! and its collision model has no palm box behind the fingers (the palm is the first contact).

use engine::{Choice, Realisation};

use super::settings::HandModel;

/// A human thumb-finger pinch opens to at most this (m).
pub const HUMAN_PINCH_OPENING: f64 = 0.10;
/// A human lateral pinch (thumb pad on the side of the index) opens to at most this (m).
pub const HUMAN_LATERAL_OPENING: f64 = 0.04;
/// Fingertips spread round a disk or ball reach across the hand span, thumb tip to little
/// finger tip: 190-220 mm in adults (rules/hands.facts), the lower end taken (m).
pub const HUMAN_SPREAD_OPENING: f64 = 0.19;
/// A power grasp (a wrap, a power disk or sphere) formed by two faces has no palm contact: the
/// safety factor is multiplied by this to make up for it (engineering judgement).
pub const WRAP_FORCE_FACTOR: f64 = 1.5;

/// The grasp families of the Cutkosky tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Power grasps of prismatic parts (wraps): the hand closes round a long part.
    PowerPrismatic,
    /// Power grasps of round parts (disk, sphere).
    PowerCircular,
    /// Holds without a squeeze: hook, platform, push.
    NonPrehensile,
    /// The lateral pinch: the thumb against the side of the index finger.
    Lateral,
    /// The thumb against this many fingers.
    PrecisionPrismatic(u32),
    /// Precision grasps of round parts (precision disk and sphere, tripod).
    PrecisionCircular,
}

impl Family {
    /// The family of a chosen grasp: by its Cutkosky number, else by the names on its path.
    /// A Feix grasp goes by its Cutkosky counterpart, or by [`feix_family`] when it has none.
    pub fn of(choice: &Choice) -> Family {
        if let Some(f) = feix_family(choice) {
            return f;
        }
        match choice.number {
            Some(1..=5) => Family::PowerPrismatic,
            Some(10 | 11) => Family::PowerCircular,
            Some(15) => Family::NonPrehensile,
            Some(16) => Family::Lateral,
            Some(6) => Family::PrecisionPrismatic(4),
            Some(7) => Family::PrecisionPrismatic(3),
            Some(8) => Family::PrecisionPrismatic(2),
            Some(9) => Family::PrecisionPrismatic(1),
            Some(12..=14) => Family::PrecisionCircular,
            _ => {
                let has = |w: &str| choice.path.iter().any(|p| p.contains(w));
                if has("non_prehensile") || has("hook") || has("platform") {
                    Family::NonPrehensile
                } else if has("lateral") {
                    Family::Lateral
                } else if has("precision") && has("circular") {
                    Family::PrecisionCircular
                } else if has("precision") {
                    Family::PrecisionPrismatic(1)
                } else if has("circular") {
                    Family::PowerCircular
                } else {
                    Family::PowerPrismatic
                }
            }
        }
    }

    fn is_power(self) -> bool {
        matches!(self, Family::PowerPrismatic | Family::PowerCircular)
    }
}

/// How a grasp is planned.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Two opposed pads or fingertips squeezing the part.
    TwoFinger,
    /// Three fingertips in force closure.
    ThreeContact,
    /// No squeeze: the part hangs on, rests on or is pushed by the hand.
    NonPrehensile,
}

impl Kind {
    /// The strategy's kind as the plan names it.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::TwoFinger => "two_finger",
            Kind::ThreeContact => "three_contact",
            Kind::NonPrehensile => "non_prehensile",
        }
    }
}

/// The plan of realisation: what to search and with which pads, reach and force.
#[derive(Clone, Debug)]
pub struct Strategy {
    /// How many contacts and how they are made.
    pub kind: Kind,
    /// The grasp family the realisation came from.
    pub family: Family,
    /// The engine's verdict.
    pub engine: Realisation,
    /// Pad [width, length] at each contact.
    pub pad: [f64; 2],
    /// The least opening of the hand (m).
    pub min_opening: f64,
    /// The widest opening of the hand (m).
    pub max_opening: f64,
    /// Force before planner.max_force_fraction (N per finger).
    pub force_limit: f64,
    /// Multiplies the safety factor.
    pub force_factor: f64,
    /// Finger width for the hand's collision model.
    pub finger_width: f64,
    /// The palm box of the collision model, when not the hand's (palm opposition: the palm is
    /// itself a contact, so only a thin bar joins the two virtual fingers).
    pub palm: Option<[f64; 3]>,
    /// How the hand realises the grasp, in words ("two pads on two opposite faces").
    pub model: String,
    /// The hand's parts that act as the grasp's virtual fingers ("finger a", "hand").
    pub virtual_fingers: Vec<String>,
    /// A note for the plan on how the realisation differs from the grasp, when it does.
    pub note: Option<String>,
}

/// The strategy for `choice` on `hand`.
pub fn strategy(choice: &Choice, hand: &HandModel) -> Strategy {
    let family = Family::of(choice);
    let base = Strategy {
        kind: Kind::TwoFinger,
        family,
        engine: choice.realisation,
        pad: hand.pad,
        min_opening: hand.min_opening,
        max_opening: hand.max_opening,
        force_limit: hand.max_force,
        force_factor: 1.0,
        finger_width: hand.finger_width,
        palm: None,
        model: String::new(),
        virtual_fingers: vec!["finger a".into(), "finger b".into()],
        note: None,
    };
    if family == Family::NonPrehensile {
        return feix_adjusted(
            choice,
            Strategy {
                kind: Kind::NonPrehensile,
                model: "no squeeze: the hand carries or pushes the part through one contact".into(),
                virtual_fingers: vec!["hand".into()],
                ..base
            },
        );
    }
    let s = match hand.kind.as_str() {
        "human" => human(base, hand),
        "three_finger" => three_finger(base, hand),
        "parallel_jaw" => jaw(base, hand),
        other => {
            let mut s = jaw(base, hand);
            s.note = Some(format!(
                "hand kind `{other}` is planned as a parallel jaw with its pads and opening"
            ));
            s
        }
    };
    feix_adjusted(choice, s)
}

fn jaw(base: Strategy, hand: &HandModel) -> Strategy {
    let family = base.family;
    let mut s = Strategy {
        force_limit: hand.max_force,
        model: "two pads on two opposite faces (parallel jaw)".into(),
        ..base
    };
    if family.is_power() {
        s.force_factor = WRAP_FORCE_FACTOR;
        s.note = Some(format!(
            "a power grasp approximated by the jaw's two-face grip: no palm contact, so the safety factor is raised by {WRAP_FORCE_FACTOR}x"
        ));
    } else if family == Family::PrecisionCircular {
        s.note = Some(
            "a circular grasp approximated by two pads across the part: three contacts become two"
                .into(),
        );
    } else if s.engine == Realisation::Approximated {
        s.note = Some("the jaw's two pads stand in for the grasp's fingers".into());
    }
    s
}

fn three_finger(base: Strategy, hand: &HandModel) -> Strategy {
    let family = base.family;
    match family {
        Family::PrecisionPrismatic(_) | Family::Lateral => Strategy {
            model: "one finger against the other two, as two pads on two faces".into(),
            virtual_fingers: vec!["finger 1".into(), "fingers 2-3".into()],
            force_limit: hand.pinch_force,
            ..base
        },
        _ => Strategy {
            kind: Kind::ThreeContact,
            model: "three fingertips round an axis of the part".into(),
            virtual_fingers: vec!["finger 1".into(), "finger 2".into(), "finger 3".into()],
            force_limit: hand.pinch_force,
            note: family
                .is_power()
                .then(|| "a power grasp formed by three fingertips: no palm contact".to_string()),
            force_factor: if family.is_power() {
                WRAP_FORCE_FACTOR
            } else {
                1.0
            },
            ..base
        },
    }
}

fn human(base: Strategy, hand: &HandModel) -> Strategy {
    let family = base.family;
    match family {
        Family::PrecisionPrismatic(n) => {
            let fingers = match n {
                1 => "index".to_string(),
                2 => "index, middle".to_string(),
                3 => "index, middle, ring".to_string(),
                _ => "index..little".to_string(),
            };
            Strategy {
                model: format!("thumb pad against {n} finger pad(s) (Feix: pad opposition)"),
                virtual_fingers: vec!["thumb".into(), fingers],
                max_opening: hand.max_opening.min(HUMAN_PINCH_OPENING),
                force_limit: hand.pinch_force,
                ..base
            }
        }
        Family::Lateral => Strategy {
            model: "thumb pad against the side of the index (Feix: side opposition)".into(),
            virtual_fingers: vec!["thumb".into(), "side of the index".into()],
            max_opening: hand.max_opening.min(HUMAN_LATERAL_OPENING),
            force_limit: hand.pinch_force,
            ..base
        },
        Family::PrecisionCircular => Strategy {
            kind: Kind::ThreeContact,
            model: "thumb, index and middle fingertips round an axis (Feix: pad opposition)".into(),
            virtual_fingers: vec!["thumb".into(), "index".into(), "middle".into()],
            max_opening: hand.max_opening.max(HUMAN_SPREAD_OPENING),
            force_limit: hand.pinch_force,
            ..base
        },
        _ => Strategy {
            model: "palm against the fingers 2-5 (Feix: palm opposition), as two large pads".into(),
            virtual_fingers: vec!["palm".into(), "fingers 2-5".into()],
            pad: [4.0 * hand.finger_width, hand.pad[1]],
            finger_width: 4.0 * hand.finger_width,
            palm: Some([1e-3, 1e-3, 1e-3]),
            force_limit: hand.max_force,
            ..base
        },
    }
}

// ---------------------------------------------------------------------------------------------
// Feix grasps (taxonomy/feix.tax). A Feix grasp with a Cutkosky counterpart (#1-#16) is planned
// as that grasp. The seventeen Cutkosky lacks are planned as the family whose contacts they
// share: by opposition and the fingers of virtual finger 2 (Feix et al. 2016):
//
// | Feix                                                   | planned as                          |
// |--------------------------------------------------------|-------------------------------------|
// | #17 index finger extension, #30 palmar (palm)          | power prismatic (palm vs fingers)   |
// | #24 tip pinch, #31 ring, #33 inferior pincer (1 vs 2)  | precision prismatic, thumb vs 1     |
// | #18 extension type (1 vs 2-4)                          | precision prismatic, thumb vs 3     |
// | #19 distal type, #22 parallel extension (1 vs 2-5)     | precision prismatic, thumb vs 4     |
// | #20 writing tripod, #21 tripod variation, #25 lateral  | precision circular: three contacts  |
// |   tripod, #26 sphere 4 finger, #27 quadpod, #28 sphere |   round the part                    |
// |   3 finger                                             |                                     |
// | #23 adduction grip, #29 stick, #32 ventral (side)      | lateral: two contacts, side of a    |
// |                                                        |   finger                            |

/// The family of a Feix grasp, or `None` for a grasp of another taxonomy.
pub fn feix_family(choice: &Choice) -> Option<Family> {
    if &*choice.node.taxonomy != "feix" {
        return None;
    }
    let by_cutkosky = |n: u32| match n {
        1..=5 => Some(Family::PowerPrismatic),
        6 => Some(Family::PrecisionPrismatic(4)),
        7 => Some(Family::PrecisionPrismatic(3)),
        8 => Some(Family::PrecisionPrismatic(2)),
        9 => Some(Family::PrecisionPrismatic(1)),
        10 | 11 => Some(Family::PowerCircular),
        12..=14 => Some(Family::PrecisionCircular),
        15 => Some(Family::NonPrehensile),
        16 => Some(Family::Lateral),
        _ => None,
    };
    if let Some(n) = choice
        .mapped
        .iter()
        .find(|m| &*m.node.taxonomy == "cutkosky")
        .and_then(|m| m.number)
    {
        return by_cutkosky(n);
    }
    match choice.number? {
        17 | 30 => Some(Family::PowerPrismatic),
        24 | 31 | 33 => Some(Family::PrecisionPrismatic(1)),
        18 => Some(Family::PrecisionPrismatic(3)),
        19 | 22 => Some(Family::PrecisionPrismatic(4)),
        20 | 21 | 25..=28 => Some(Family::PrecisionCircular),
        23 | 29 | 32 => Some(Family::Lateral),
        _ => None,
    }
}

/// Says which family a Feix grasp without a Cutkosky counterpart was planned as; #23 holds the
/// part between two fingers, not against the thumb.
fn feix_adjusted(choice: &Choice, mut s: Strategy) -> Strategy {
    if &*choice.node.taxonomy != "feix" || !choice.mapped.is_empty() {
        return s;
    }
    if choice.number == Some(23) && s.virtual_fingers.first().is_some_and(|v| v == "thumb") {
        s.model = "the sides of the index and middle fingers (Feix: side opposition)".into();
        s.virtual_fingers = vec!["side of the index".into(), "side of the middle".into()];
    }
    let family = match s.family {
        Family::PowerPrismatic => "a power wrap",
        Family::PowerCircular => "a power circular grasp",
        Family::NonPrehensile => "a non-prehensile hold",
        Family::Lateral => "a lateral pinch",
        Family::PrecisionPrismatic(_) => "a pad pinch",
        Family::PrecisionCircular => "a circular precision grasp",
    };
    let feix = format!(
        "Feix #{} {}, which Cutkosky lacks, is planned as {family}",
        choice.number.map(|n| n.to_string()).unwrap_or_default(),
        choice.label
    );
    s.note = Some(match s.note.take() {
        Some(n) => format!("{feix}; {n}"),
        None => feix,
    });
    s
}
