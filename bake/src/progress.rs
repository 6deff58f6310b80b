//! Progress on stderr: a bar on a terminal, one plain line per finished item otherwise (CI logs, pipes).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use indicatif::{ProgressBar, ProgressStyle};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgressMode {
    /// A bar when stderr is a terminal, plain lines when it is not.
    Auto,
    /// Plain lines.
    Plain,
    /// Nothing (library use, tests).
    Hidden,
}

const BAR_TEMPLATE: &str = "{prefix:>8} [{bar:30}] {pos}/{len} {elapsed_precise} {wide_msg}";

pub struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    stage: Mutex<(String, usize)>,
    done: AtomicUsize,
}

impl Progress {
    pub fn new(mode: ProgressMode) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (mode == ProgressMode::Auto && terminal).then(|| {
            let bar = ProgressBar::new(0);
            bar.enable_steady_tick(std::time::Duration::from_millis(100));
            bar
        });
        let plain = mode == ProgressMode::Plain || (mode == ProgressMode::Auto && !terminal);
        Progress {
            bar,
            plain,
            stage: Mutex::new((String::new(), 0)),
            done: AtomicUsize::new(0),
        }
    }

    /// A stage without countable items.
    pub fn stage(&self, name: &str) {
        self.stage_items(name, 0);
    }

    pub fn stage_items(&self, name: &str, items: usize) {
        *self.stage.lock().expect("progress lock") = (name.to_owned(), items);
        self.done.store(0, Ordering::Relaxed);
        if let Some(bar) = &self.bar {
            // A stage without countable work shows a spinner, not an empty bar.
            let template = match items {
                0 => "{prefix:>8} {spinner} {elapsed_precise}",
                _ => BAR_TEMPLATE,
            };
            bar.set_message("");
            bar.set_position(0);
            bar.set_length(items as u64);
            bar.set_prefix(name.to_owned());
            bar.set_style(
                ProgressStyle::with_template(template)
                    .expect("the template is valid")
                    .progress_chars("=> "),
            );
        } else if self.plain {
            match items {
                0 => eprintln!("[bake] {name}"),
                _ => eprintln!("[bake] {name}: {items} items"),
            }
        }
    }

    /// One item of the current stage is done.
    pub fn item(&self, label: &str) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(bar) = &self.bar {
            bar.set_message(label.to_owned());
            bar.inc(1);
        } else if self.plain {
            let (stage, items) = self.stage.lock().expect("progress lock").clone();
            eprintln!("[bake] {stage} {done}/{items} {label}");
        }
    }

    pub fn warn(&self, message: &str) {
        match &self.bar {
            Some(bar) => bar.println(format!("warning: {message}")),
            None if self.plain => eprintln!("warning: {message}"),
            None => {}
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
