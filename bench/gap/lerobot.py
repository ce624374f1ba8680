"""A minimal LeRobot v3.0 dataset writer (numpy + pyarrow) for the gap benchmark.

Written against the published layout, independently of closedloop's Rust writer, so that
the benchmark's "real" datasets exercise the reader the way a dataset made by anyone else
would:

    meta/info.json                            features, fps, counts, path templates
    meta/stats.json                           per-feature min/max/mean/std/count
    meta/tasks.parquet                        task -> task_index
    meta/episodes/chunk-000/file-000.parquet  one row per episode (+ optional extra columns)
    data/chunk-000/file-000.parquet           one row per frame

Vector features are float32 `fixed_size_list`s, except one of a single value, which is a
plain float32 column as LeRobot writes shape [1] (its loader refuses a list of one); the
standard columns `timestamp`,
`frame_index`, `episode_index`, `index`, `task_index` are filled here.
"""

import json
import os
import shutil
import tempfile

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq


def write_dataset(root, fps, features, episodes, task="gap benchmark", robot_type=None,
                  episode_columns=None):
    """Writes a dataset to `root` (replaced atomically).

    features: {key: [name, ...]} for float32 vector features (e.g. "observation.state").
    episodes: list of {key: array (T, len(names))}, every key of `features` present.
    episode_columns: optional {column: [per-episode list of floats]} added to the episode
        table (e.g. "initial_qpos").
    """
    tmp = tempfile.mkdtemp(prefix=".lerobot-", dir=os.path.dirname(os.path.abspath(root)) or ".")
    try:
        _write(tmp, fps, features, episodes, task, robot_type, episode_columns or {})
        if os.path.exists(root):
            shutil.rmtree(root)
        os.replace(tmp, root)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _fixed_list(values, width):
    flat = pa.array(np.asarray(values, dtype=np.float32).reshape(-1), type=pa.float32())
    return pa.FixedSizeListArray.from_arrays(flat, width)


def _write(root, fps, features, episodes, task, robot_type, episode_columns):
    lengths = [len(next(iter(ep.values()))) for ep in episodes]
    total = int(sum(lengths))
    cols, fields = {}, []
    for key, names in features.items():
        data = np.concatenate([np.asarray(ep[key], dtype=np.float64) for ep in episodes])
        assert data.shape == (total, len(names)), (key, data.shape, len(names))
        cols[key] = (pa.array(data[:, 0].astype(np.float32), type=pa.float32())
                     if len(names) == 1 else _fixed_list(data, len(names)))
    frame_index = np.concatenate([np.arange(n) for n in lengths]).astype(np.int64)
    episode_index = np.concatenate([np.full(n, i) for i, n in enumerate(lengths)]).astype(np.int64)
    cols["timestamp"] = pa.array((frame_index / fps).astype(np.float32))
    cols["frame_index"] = pa.array(frame_index)
    cols["episode_index"] = pa.array(episode_index)
    cols["index"] = pa.array(np.arange(total, dtype=np.int64))
    cols["task_index"] = pa.array(np.zeros(total, dtype=np.int64))
    os.makedirs(os.path.join(root, "data/chunk-000"))
    pq.write_table(pa.table(cols), os.path.join(root, "data/chunk-000/file-000.parquet"))

    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
    ep_cols = {
        "episode_index": pa.array(np.arange(len(episodes), dtype=np.int64)),
        "tasks": pa.array([[task]] * len(episodes), type=pa.list_(pa.string())),
        "length": pa.array(np.asarray(lengths, dtype=np.int64)),
        "data/chunk_index": pa.array(np.zeros(len(episodes), dtype=np.int64)),
        "data/file_index": pa.array(np.zeros(len(episodes), dtype=np.int64)),
        "dataset_from_index": pa.array(starts),
        "dataset_to_index": pa.array(starts + np.asarray(lengths, dtype=np.int64)),
    }
    for name, per_episode in episode_columns.items():
        ep_cols[name] = pa.array([list(map(float, v)) for v in per_episode],
                                 type=pa.list_(pa.float64()))
    os.makedirs(os.path.join(root, "meta/episodes/chunk-000"))
    pq.write_table(pa.table(ep_cols), os.path.join(root, "meta/episodes/chunk-000/file-000.parquet"))
    # pandas index metadata: LeRobot reads tasks.parquet with pandas and takes the task
    # strings from the index (without it they would come back as 0, 1, ...).
    pandas_meta = {
        "index_columns": ["task"], "column_indexes": [],
        "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
             "numpy_type": "int64", "metadata": None},
            {"name": "task", "field_name": "task", "pandas_type": "unicode",
             "numpy_type": "object", "metadata": None},
        ],
        "creator": {"library": "pyarrow", "version": pa.__version__}, "pandas_version": "2.2.0",
    }
    tasks = pa.table({"task_index": pa.array([0], type=pa.int64()), "task": pa.array([task])})
    tasks = tasks.replace_schema_metadata({"pandas": json.dumps(pandas_meta)})
    pq.write_table(tasks, os.path.join(root, "meta/tasks.parquet"))

    stats = {}
    for key in features:
        data = np.concatenate([np.asarray(ep[key], dtype=np.float64) for ep in episodes])
        stats[key] = {"min": data.min(0).tolist(), "max": data.max(0).tolist(),
                      "mean": data.mean(0).tolist(), "std": data.std(0).tolist(),
                      "count": [int(total)]}
    with open(os.path.join(root, "meta/stats.json"), "w") as f:
        json.dump(stats, f, indent=2)

    feats = {key: {"dtype": "float32", "shape": [len(names)], "names": list(names)}
             for key, names in features.items()}
    feats["timestamp"] = {"dtype": "float32", "shape": [1], "names": None}
    for k in ("frame_index", "episode_index", "index", "task_index"):
        feats[k] = {"dtype": "int64", "shape": [1], "names": None}
    info = {
        "codebase_version": "v3.0",
        "robot_type": robot_type,
        "total_episodes": len(episodes),
        "total_frames": total,
        "total_tasks": 1,
        "chunks_size": 1000,
        "data_files_size_in_mb": 100,
        "video_files_size_in_mb": 500,
        "fps": int(fps),
        "splits": {"train": f"0:{len(episodes)}"},
        "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "video_path": None,
        "features": feats,
    }
    with open(os.path.join(root, "meta/info.json"), "w") as f:
        json.dump(info, f, indent=2)
