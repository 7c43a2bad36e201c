//! The runtime without Symbolica: a copy of this tree built with `--no-default-features` uses
//! the committed generated code (controller/generated/), has no Symbolica in its dependency
//! graph, walks bitwise like the default build, and refuses to build when a model file or the
//! generator no longer matches the committed code — naming the file and what to do.
//!
//! The copy builds in its own target folder (a cold build of the runtime's dependencies, about
//! two minutes on two cores); nothing of it runs Symbolica.

#[path = "support/scratch.rs"]
mod scratch;

use std::path::Path;
use std::process::{Command, Output};

use scratch::Scratch;

const TREE: &[&str] = &[
    "Cargo.toml",
    "Cargo.lock",
    "build.rs",
    ".cargo",
    "codegen",
    "controller",
    "export",
    "simulation",
    "src",
    "models",
    "scenarios",
    "assets",
    "benches",
];

fn copy_dir(from: &Path, to: &Path) {
    if from.is_dir() {
        std::fs::create_dir_all(to).unwrap();
        for entry in std::fs::read_dir(from).unwrap() {
            let entry = entry.unwrap();
            copy_dir(&entry.path(), &to.join(entry.file_name()));
        }
    } else {
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(from, to).unwrap();
    }
}

fn cargo(dir: &Path, args: &[&str]) -> Output {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    Command::new(cargo)
        .args(args)
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .output()
        .expect("run cargo")
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr)
}

fn build(dir: &Path) -> Output {
    cargo(
        dir,
        &[
            "build",
            "--release",
            "--offline",
            "--no-default-features",
            "--bin",
            "biped",
        ],
    )
}

fn walk(biped: &Path, out: &Path) {
    let o = Command::new(biped)
        .args(["walk", "--no-figures", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn the_runtime_builds_from_the_committed_code_and_refuses_stale_code() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let copy = Scratch::new("committed");
    for item in TREE {
        copy_dir(&root.join(item), &copy.join(item));
    }

    // the dependency graph: Symbolica with the default features, none without
    let with = cargo(
        &copy,
        &["tree", "--offline", "-e", "features", "-p", "biped"],
    );
    assert!(with.status.success(), "{}", text(&with));
    assert!(
        text(&with).contains("symbolica"),
        "the default build regenerates with Symbolica"
    );
    let without = cargo(
        &copy,
        &[
            "tree",
            "--offline",
            "-e",
            "features",
            "--no-default-features",
            "-p",
            "biped",
        ],
    );
    assert!(without.status.success(), "{}", text(&without));
    assert!(!text(&without).contains("symbolica"), "{}", text(&without));

    // the committed code builds and walks bitwise like the default build
    let o = build(&copy);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!text(&o).contains("Compiling symbolica"), "{}", text(&o));
    let (a, b) = (copy.join("walk-committed"), copy.join("walk-default"));
    walk(&copy.join("target/release/biped"), &a);
    walk(Path::new(env!("CARGO_BIN_EXE_biped")), &b);
    for file in ["trajectory.csv", "summary.json"] {
        let (x, y) = (
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
        );
        assert!(
            x == y,
            "{file} differs between the committed and the regenerated build"
        );
    }

    // a changed model file: the build fails, naming it and the way to regenerate
    let model = copy.join("models/paper.toml");
    let original = std::fs::read_to_string(&model).unwrap();
    std::fs::write(&model, original.replace("mass = 50.0", "mass = 55.0")).unwrap();
    let o = build(&copy);
    assert!(!o.status.success(), "a stale model must fail the build");
    let message = text(&o);
    for e in ["models/paper.toml changed", "regenerate", "BIPED_BLESS=1"] {
        assert!(message.contains(e), "{message:?} should mention {e:?}");
    }
    std::fs::write(&model, &original).unwrap();

    // a new model file without committed code
    std::fs::write(
        copy.join("models/extra.toml"),
        std::fs::read_to_string(copy.join("models/heavy.toml"))
            .unwrap()
            .replace("name = \"heavy\"", "name = \"extra\""),
    )
    .unwrap();
    let o = build(&copy);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("models/extra.toml has no committed generated code"),
        "{}",
        text(&o)
    );
    std::fs::remove_file(copy.join("models/extra.toml")).unwrap();

    // a changed generator
    let lib = copy.join("codegen/src/lib.rs");
    let code = std::fs::read_to_string(&lib).unwrap();
    std::fs::write(&lib, code.clone() + "\n// a change\n").unwrap();
    let o = build(&copy);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("the generator (codegen/src"),
        "{}",
        text(&o)
    );
    std::fs::write(&lib, code).unwrap();

    // restored: builds again
    assert!(build(&copy).status.success());
}
