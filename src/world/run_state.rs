//! The run state a checkpoint holds, declared by its owners: each plugin names the
//! resources (or the parts of them) and the entities that change during a run, and how they
//! go back into a freshly built world. Configuration is not saved: the restarted scene
//! builds it again from its own scenario, which `scenario::restart` has compared with the
//! checkpoint's.

use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;

type SaveFn = Box<dyn Fn(&mut World) -> Result<Vec<u8>, String> + Send + Sync>;
type RestoreFn = Box<dyn Fn(&mut World, &[u8]) -> Result<(), String> + Send + Sync>;

/// One named piece of run state.
struct Entry {
    name: &'static str,
    /// Whether this scene has it (a resource some settings leave out).
    present: fn(&World) -> bool,
    /// Part of the bodies' state, which another scene may start from ([`RunState::load_initial`]).
    initial: bool,
    /// How such a scene takes it, if not as a continued run does.
    restore_initial: Option<RestoreFn>,
    /// What such a scene takes when the checkpoint lacks the piece (its scene had none of
    /// it), encoded; `None`: the build's state stays.
    when_missing: Option<Vec<u8>>,
    /// An output's state, which a continued run may add or drop ([`Declared::optional`]).
    optional: bool,
    save: SaveFn,
    restore: RestoreFn,
}

fn always(_: &World) -> bool {
    true
}

/// How many particles a checkpoint put back (ids below this): the pieces restored after the
/// particles tell theirs from those the new build added.
#[derive(Resource, Clone, Copy, Debug)]
pub struct LoadedParticles(pub u32);

/// Where the first part of a continued run wrote its outputs: its outputs find the files
/// before the checkpoint there (the dump frames, in a run folder of their own).
#[derive(Resource, Clone, Debug)]
pub struct ContinuedFrom {
    /// The first part's dump folders, in output order (its `Particles` and `Bonds`).
    pub dumps: Vec<std::path::PathBuf>,
}

/// Every piece of run state of a scene, in build order.
#[derive(Default)]
pub struct RunState(Vec<Entry>);

/// A piece just declared.
pub struct Declared<'a>(&'a mut Entry);

impl Declared<'_> {
    /// The piece is part of the bodies' state (particles, bonds, their contacts), which a
    /// scene's `start_from` takes as its state at t = 0; the rest (clock, accounts, series)
    /// starts afresh there.
    pub fn initial_state(self) {
        self.0.initial = true;
    }

    /// The piece belongs to an output that a continued run may add or drop: restored when
    /// the checkpoint and the scene both have it, else left as the build made it.
    pub fn optional(self) {
        self.0.optional = true;
    }
}

/// How an optional piece is named in a checkpoint, so that a scene without it knows it may
/// pass it over.
const OPTIONAL_MARK: &str = "?";

fn encode<S: Serialize>(name: &str, value: &S) -> Result<Vec<u8>, String> {
    postcard::to_stdvec(value).map_err(|e| format!("cannot encode the state {name}: {e}"))
}

pub(crate) fn decode<S: DeserializeOwned>(name: &str, bytes: &[u8]) -> Result<S, String> {
    postcard::from_bytes(bytes).map_err(|e| format!("the checkpoint's state {name} does not decode ({e}): written by another version of flexdem?"))
}

fn missing(name: &str) -> String {
    format!("the scene has no resource for the state {name}")
}

impl RunState {
    /// A resource that is run state through and through (when the scene has it).
    pub fn resource<R: Resource + Serialize + DeserializeOwned>(&mut self, name: &'static str) -> Declared<'_> {
        self.resource_with_config::<R>(name, |_, _| {})
    }

    /// A resource that also holds configuration: saved whole, and on restore `keep` copies
    /// the configuration the new build set (`new`) into the saved value before it goes in.
    pub fn resource_with_config<R: Resource + Serialize + DeserializeOwned>(&mut self, name: &'static str, keep: fn(new: &R, saved: &mut R)) -> Declared<'_> {
        self.push(Entry {
            name,
            present: |world| world.contains_resource::<R>(),
            initial: false,
            restore_initial: None,
            when_missing: None,
            optional: false,
            save: Box::new(move |world| encode(name, world.get_resource::<R>().ok_or_else(|| missing(name))?)),
            restore: Box::new(move |world, bytes| {
                let mut saved = decode::<R>(name, bytes)?;
                keep(world.get_resource::<R>().ok_or_else(|| missing(name))?, &mut saved);
                world.insert_resource(saved);
                Ok(())
            }),
        })
    }

    /// The run-state part `S` of a resource (when the scene has it): `get` takes it out,
    /// `set` puts it into the resource the new build made.
    pub fn part<R: Resource<Mutability = Mutable>, S: Serialize + DeserializeOwned + 'static>(
        &mut self,
        name: &'static str,
        get: fn(&R) -> S,
        set: fn(&mut R, S) -> Result<(), String>,
    ) -> Declared<'_> {
        self.push(Entry {
            name,
            present: |world| world.contains_resource::<R>(),
            initial: false,
            restore_initial: None,
            when_missing: None,
            optional: false,
            save: Box::new(move |world| encode(name, &get(world.get_resource::<R>().ok_or_else(|| missing(name))?))),
            restore: Box::new(move |world, bytes| {
                let value = decode::<S>(name, bytes)?;
                set(&mut *world.get_resource_mut::<R>().ok_or_else(|| missing(name))?, value)
            }),
        })
    }

    /// State read and written by hand (entities): `save` gathers it, `restore` puts it into
    /// the new world.
    pub fn custom<S: Serialize + DeserializeOwned + 'static>(&mut self, name: &'static str, save: fn(&mut World) -> S, restore: fn(&mut World, S) -> Result<(), String>) -> Declared<'_> {
        self.push(Entry {
            name,
            present: always,
            initial: false,
            restore_initial: None,
            when_missing: None,
            optional: false,
            save: Box::new(move |world| encode(name, &save(world))),
            restore: Box::new(move |world, bytes| restore(world, decode::<S>(name, bytes)?)),
        })
    }

    /// As [`RunState::custom`], part of the bodies' state, which a scene started from it
    /// takes with `restore_initial` (its settings may differ: other walls).
    pub fn custom_initial<S: Serialize + DeserializeOwned + 'static>(
        &mut self,
        name: &'static str,
        save: fn(&mut World) -> S,
        restore: fn(&mut World, S) -> Result<(), String>,
        restore_initial: fn(&mut World, S) -> Result<(), String>,
    ) {
        let entry = self.custom(name, save, restore).0;
        entry.initial = true;
        entry.restore_initial = Some(Box::new(move |world, bytes| restore_initial(world, decode::<S>(name, bytes)?)));
    }

    /// As [`RunState::custom_initial`], and a scene started from a checkpoint that lacks
    /// the piece takes `S::default()` with `restore_initial` (a brake ring of its own on a
    /// cable that settled without one).
    pub fn custom_initial_or_default<S: Serialize + DeserializeOwned + Default + 'static>(
        &mut self,
        name: &'static str,
        save: fn(&mut World) -> S,
        restore: fn(&mut World, S) -> Result<(), String>,
        restore_initial: fn(&mut World, S) -> Result<(), String>,
    ) {
        // A default value (an empty list) always encodes.
        let default = encode(name, &S::default()).expect("a default state encodes");
        self.custom_initial(name, save, restore, restore_initial);
        self.0.last_mut().expect("just pushed").when_missing = Some(default);
    }

    fn push(&mut self, entry: Entry) -> Declared<'_> {
        self.0.push(entry);
        Declared(self.0.last_mut().expect("just pushed"))
    }

    /// The pieces this scene has.
    fn present<'a>(&'a self, world: &'a World) -> impl Iterator<Item = &'a Entry> + 'a {
        self.0.iter().filter(|e| (e.present)(world))
    }

    /// Every piece this scene has, encoded.
    pub fn save(&self, world: &mut World) -> Result<Vec<(String, Vec<u8>)>, String> {
        let entries: Vec<&Entry> = self.0.iter().filter(|e| (e.present)(world)).collect();
        let name = |e: &Entry| if e.optional { format!("{}{OPTIONAL_MARK}", e.name) } else { e.name.to_owned() };
        entries.into_iter().map(|e| Ok((name(e), (e.save)(world)?))).collect()
    }

    /// Puts the bodies' state back into a scene that starts from it at t = 0: the pieces
    /// marked [`Declared::initial_state`] that both have, in declaration order.
    pub fn load_initial(&self, world: &mut World, sections: &[(String, Vec<u8>)]) -> Result<(), String> {
        for entry in self.0.iter().filter(|e| e.initial) {
            if !(entry.present)(world) {
                continue;
            }
            let restore = entry.restore_initial.as_ref().unwrap_or(&entry.restore);
            match sections.iter().find(|s| s.0 == entry.name) {
                Some((_, bytes)) => restore(world, bytes)?,
                None => {
                    if let Some(bytes) = &entry.when_missing {
                        restore(world, bytes)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Puts every piece back. The checkpoint must hold exactly the pieces this scene has:
    /// an error names those missing and those extra (the scenes differ in a plugin).
    pub fn restore(&self, world: &mut World, sections: &[(String, Vec<u8>)]) -> Result<(), String> {
        let names: Vec<&str> = self.present(world).filter(|e| !e.optional).map(|e| e.name).collect();
        let missing: Vec<&str> = names.iter().copied().filter(|n| !sections.iter().any(|s| s.0 == *n)).collect();
        let extra: Vec<&str> = sections.iter().map(|s| s.0.as_str()).filter(|n| !n.ends_with(OPTIONAL_MARK) && !names.contains(n)).collect();
        if !missing.is_empty() || !extra.is_empty() {
            let mut why = Vec::new();
            if !missing.is_empty() {
                why.push(format!("this scene keeps {} which the checkpoint lacks", missing.join(", ")));
            }
            if !extra.is_empty() {
                why.push(format!("the checkpoint holds {} which this scene has no use for", extra.join(", ")));
            }
            return Err(format!("the checkpoint was written by a scene with other plugins: {}", why.join("; ")));
        }
        for (name, bytes) in sections {
            let (name, optional) = match name.strip_suffix(OPTIONAL_MARK) {
                Some(n) => (n, true),
                None => (name.as_str(), false),
            };
            let entry = self.0.iter().find(|e| e.name == name && e.optional == optional && (e.present)(world));
            match entry {
                Some(entry) => (entry.restore)(world, bytes)?,
                None if optional => {}
                None => unreachable!("checked above"),
            }
        }
        Ok(())
    }
}
