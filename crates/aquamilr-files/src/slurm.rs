//! Slurm batch scripts for a sweep: a job array running one shard per task, and a merge job
//! that runs after every task succeeded.

use std::path::Path;

/// What the batch scripts need.
pub struct SlurmJob<'a> {
    /// The sweep's name (job names).
    pub name: &'a str,
    /// The aquamilr binary, absolute.
    pub binary: &'a Path,
    /// The sweep file, absolute.
    pub sweep: &'a Path,
    /// The output folder, absolute: shards go to `shards/shard-K`, the merge to `merged`.
    pub out: &'a Path,
    /// Number of shards (array tasks).
    pub shards: usize,
    /// CPUs per task (and worker threads per shard).
    pub cpus_per_task: usize,
    /// Wall-time limit per task, HH:MM:SS.
    pub time: &'a str,
    /// Partition, if not the default.
    pub partition: Option<&'a str>,
    /// Trials per configuration, if overridden.
    pub trials: Option<usize>,
}

fn quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', "'\\''"))
}

impl SlurmJob<'_> {
    fn header(&self, job: &str, log: &str) -> String {
        let mut text = format!(
            "#!/bin/bash\n#SBATCH --job-name={job}\n#SBATCH --output={}/slurm/{log}\n#SBATCH --time={}\n",
            self.out.display(),
            self.time
        );
        if let Some(partition) = self.partition {
            text += &format!("#SBATCH --partition={partition}\n");
        }
        text
    }

    /// The folder of shard `k`.
    pub fn shard_dir(&self, k: usize) -> std::path::PathBuf {
        self.out.join("shards").join(format!("shard-{k}"))
    }

    /// The job-array script: task K runs `aquamilr sweep --shard K/N` with `--jobs` from the
    /// task's CPUs. Rerunning a task resumes its shard.
    pub fn array_script(&self) -> String {
        let mut text = self.header(&format!("aquamilr-{}", self.name), "shard-%a.log");
        text += &format!(
            "#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={}\n",
            self.shards - 1,
            self.cpus_per_task
        );
        text += "set -euo pipefail\n";
        let trials = self.trials.map(|t| format!(" --trials {t}")).unwrap_or_default();
        text += &format!(
            "exec {} sweep {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --jobs \"${{SLURM_CPUS_PER_TASK:-{}}}\"{trials} --out {}/shards/shard-\"${{SLURM_ARRAY_TASK_ID}}\"\n",
            quote(self.binary),
            quote(self.sweep),
            self.shards,
            self.cpus_per_task,
            quote(self.out)
        );
        text
    }

    /// The merge script: merges every shard folder and redraws the figures.
    pub fn merge_script(&self) -> String {
        let mut text = self.header(&format!("aquamilr-{}-merge", self.name), "merge.log");
        text += "set -euo pipefail\n";
        let shards: Vec<String> = (0..self.shards).map(|k| quote(&self.shard_dir(k))).collect();
        let merged = self.out.join("merged");
        text += &format!("{} merge {} --out {}\n", quote(self.binary), shards.join(" "), quote(&merged));
        text += &format!("{} plot {}\n", quote(self.binary), quote(&merged));
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_hold_the_array_the_shard_and_the_merge() {
        let job = SlurmJob {
            name: "g_sweep",
            binary: Path::new("/opt/aquamilr"),
            sweep: Path::new("/data/g.json"),
            out: Path::new("/data/out"),
            shards: 4,
            cpus_per_task: 2,
            time: "01:00:00",
            partition: Some("short"),
            trials: None,
        };
        let array = job.array_script();
        assert!(array.contains("#SBATCH --array=0-3\n"));
        assert!(array.contains("#SBATCH --partition=short\n"));
        assert!(array.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\""));
        assert!(array.contains("--jobs \"${SLURM_CPUS_PER_TASK:-2}\""));
        let merge = job.merge_script();
        assert!(
            merge.contains("'/opt/aquamilr' merge '/data/out/shards/shard-0' '/data/out/shards/shard-1'")
        );
        assert!(merge.contains("--out '/data/out/merged'"));
    }
}
