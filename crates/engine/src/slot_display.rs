//! How facts print for people. The schema may declare a slot `percent` (`dexterity: percent`);
//! its values then print as percentages (`task.dexterity = 90%`) wherever a fact is shown to a
//! person: explanations, why-not's actual-against-required, the REPL, reports, case failures.
//! Printing only: the value stays the dimensionless number (0.9), so comparisons, hashing,
//! refraction and JSON are the same whichever way it prints. Only the schema decides, so the
//! same fact always prints the same way, however the problem wrote it (`90%` or `0.9`).

use std::collections::BTreeMap;

use units::format_percent;

use super::value::Value;

/// How the values of one slot print.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Shown {
    /// As [`Value`]'s `Display` prints it (`0.9`, `350 g`).
    #[default]
    Plain,
    /// Dimensionless numbers as percentages (`90%`), also inside lists and ranges; other values
    /// (an unknown, a symbol a rule wrongly put there) print plainly.
    Percent,
}

impl Shown {
    /// The slot type name (as a `slots` block writes it) that prints this way, if any.
    fn of_type(ty: &str) -> Shown {
        // `list(percent)` and `range(percent)` print their elements as percentages.
        let mut t = ty.trim();
        while let Some(inner) = t
            .strip_prefix("list(")
            .or_else(|| t.strip_prefix("range("))
            .and_then(|r| r.strip_suffix(')'))
        {
            t = inner.trim();
        }
        if t == "percent" {
            Shown::Percent
        } else {
            Shown::Plain
        }
    }

    /// The value as a person reads it.
    pub fn text(self, v: &Value) -> String {
        match self {
            Shown::Plain => v.to_string(),
            Shown::Percent => percent_text(v),
        }
    }
}

fn percent_text(v: &Value) -> String {
    match v {
        Value::Quantity(q) if q.dim.is_dimensionless() => format_percent(q.value),
        Value::List(xs) => {
            let items: Vec<String> = xs.iter().map(percent_text).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Range(r) => format!("{} .. {}", percent_text(&r.0), percent_text(&r.1)),
        other => other.to_string(),
    }
}

/// How each slot of the schema prints: the slots that do not print plainly, by kind.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlotDisplay {
    kinds: BTreeMap<String, BTreeMap<String, Shown>>,
}

impl SlotDisplay {
    /// Reads the slot types of a schema, as `(kind, slot, type as written)`
    /// (`("task", "dexterity", "percent")`).
    pub fn from_types<'a>(slots: impl IntoIterator<Item = (&'a str, &'a str, &'a str)>) -> Self {
        let mut d = SlotDisplay::default();
        for (kind, slot, ty) in slots {
            d.insert(kind, slot, Shown::of_type(ty));
        }
        d
    }

    /// Sets how `kind.slot` prints.
    pub fn insert(&mut self, kind: &str, slot: &str, shown: Shown) {
        if shown == Shown::Plain {
            if let Some(slots) = self.kinds.get_mut(kind) {
                slots.remove(slot);
            }
        } else {
            self.kinds
                .entry(kind.to_string())
                .or_default()
                .insert(slot.to_string(), shown);
        }
    }

    /// How `kind.slot` prints.
    pub fn of(&self, kind: &str, slot: &str) -> Shown {
        self.kinds
            .get(kind)
            .and_then(|s| s.get(slot))
            .copied()
            .unwrap_or_default()
    }

    /// How the fact a text names prints: `task.dexterity`, `obstacle(wall).height`. Any other
    /// text (an expression, a local's field `o.height`) prints plainly.
    pub fn of_fact(&self, text: &str) -> Shown {
        let Some((entity, slot)) = text.trim().rsplit_once('.') else {
            return Shown::Plain;
        };
        let kind = match entity.split_once('(') {
            Some((k, rest)) if rest.ends_with(')') => k,
            Some(_) => return Shown::Plain,
            None => entity,
        };
        let word =
            |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if word(kind) && word(slot) {
            self.of(kind, slot)
        } else {
            Shown::Plain
        }
    }

    /// True when every slot prints plainly.
    pub fn is_empty(&self) -> bool {
        self.kinds.values().all(BTreeMap::is_empty)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use units::Quantity;

    fn display() -> SlotDisplay {
        SlotDisplay::from_types([
            ("task", "dexterity", "percent"),
            ("task", "force", "one_of(low, medium, high)"),
            ("obstacle", "share", "list(percent)"),
            ("object", "mass", "mass"),
        ])
    }

    #[test]
    fn only_percent_slots_print_as_percentages() {
        let d = display();
        assert_eq!(d.of("task", "dexterity"), Shown::Percent);
        assert_eq!(d.of("task", "force"), Shown::Plain);
        assert_eq!(d.of("object", "mass"), Shown::Plain);
        assert_eq!(d.of("task", "sensitivity"), Shown::Plain);
        assert_eq!(d.of("hand", "dexterity"), Shown::Plain);
        assert!(!d.is_empty());
        assert!(SlotDisplay::default().is_empty());
    }

    #[test]
    fn fact_names_resolve_to_their_slot() {
        let d = display();
        assert_eq!(d.of_fact("task.dexterity"), Shown::Percent);
        assert_eq!(d.of_fact("obstacle(wall).share"), Shown::Percent);
        assert_eq!(d.of_fact("o.share"), Shown::Plain);
        assert_eq!(d.of_fact("task.dexterity * 2"), Shown::Plain);
        assert_eq!(d.of_fact("max(task.dexterity, 0.5)"), Shown::Plain);
        assert_eq!(d.of_fact("75%"), Shown::Plain);
        assert_eq!(d.of_fact(""), Shown::Plain);
    }

    #[test]
    fn percent_values_print_as_percentages() {
        let p = Shown::Percent;
        assert_eq!(p.text(&Value::scalar(0.9)), "90%");
        assert_eq!(
            p.text(&Value::list(vec![Value::scalar(0.5), Value::scalar(0.125)])),
            "[50%, 12.5%]"
        );
        assert_eq!(
            p.text(&Value::range(Value::scalar(0.3), Value::scalar(0.7))),
            "30% .. 70%"
        );
        // A value of another dimension or type is not a fraction: it prints as it is.
        let m = Value::Quantity(Quantity::kilograms(0.35));
        assert_eq!(p.text(&m), m.to_string());
        assert_eq!(p.text(&Value::symbol("low")), "low");
        assert_eq!(Shown::Plain.text(&Value::scalar(0.9)), "0.9");
    }
}
