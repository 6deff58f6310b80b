//! References computed once and committed beside the report's code, so the quick report (CI's) can
//! compare with a converged reference it could not afford to compute: the sky's (many walks a
//! direction) and the clouds' (a path tracer's many paths a pixel). Each file holds a hash of every
//! input its values depend on; a file whose hash differs from the code's is refused as stale, with the
//! command that regenerates it.

use std::path::PathBuf;

use anyhow::{Context, Result};

/// One committed reference: its file (relative to the crate) and the `report` flag that rewrites it.
pub struct Committed {
    pub file: &'static str,
    pub flag: &'static str,
}

impl Committed {
    fn path(&self) -> PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(self.file)
    }

    fn regenerate(&self) -> String {
        format!(
            "regenerate it with `cargo run --release --bin report -- {}`",
            self.flag
        )
    }

    /// Writes `body` (a JSON object) with `inputs_hash` added, whole or not at all.
    pub fn write(&self, inputs_hash: &str, mut body: serde_json::Value) -> Result<()> {
        body["inputs_hash"] = serde_json::json!(inputs_hash);
        let path = self.path();
        let temporary = path.with_extension("json.partial");
        std::fs::write(&temporary, serde_json::to_string(&body)?)
            .with_context(|| format!("writing {}", temporary.display()))?;
        std::fs::rename(&temporary, &path)
            .with_context(|| format!("writing {}", path.display()))?;
        eprintln!("wrote {}", path.display());
        Ok(())
    }

    /// The committed object, refused when its `inputs_hash` is not `inputs_hash` (`inputs` names what
    /// the hash covers, for the message).
    pub fn read(&self, inputs_hash: &str, inputs: &str) -> Result<serde_json::Value> {
        let path = self.path();
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {} ({})", path.display(), self.regenerate()))?;
        let json: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", path.display()))?;
        if json["inputs_hash"].as_str() != Some(inputs_hash) {
            anyhow::bail!(
                "{} is stale: {inputs} changed since it was written; {}",
                path.display(),
                self.regenerate()
            );
        }
        Ok(json)
    }

    /// `json[key]` as `T`, or an error naming the file and the key.
    pub fn field<T: serde::de::DeserializeOwned>(
        &self,
        json: &serde_json::Value,
        key: &str,
    ) -> Result<T> {
        serde_json::from_value(json[key].clone()).with_context(|| {
            format!(
                "{}: no valid `{key}` ({})",
                self.path().display(),
                self.regenerate()
            )
        })
    }

    /// An error for a file whose values do not fit the plan: `what`, and how to regenerate.
    pub fn mismatch(&self, what: &str) -> anyhow::Error {
        anyhow::anyhow!("{}: {what}; {}", self.path().display(), self.regenerate())
    }
}
