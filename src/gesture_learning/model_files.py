"""Reading and writing the versioned YAML model files (docs/MODEL_FORMATS.md): one place for the safe loading,
the format/version check and the atomic write that detectors.yaml and classifier.yaml share."""
import os
from typing import Dict

from gesture_learning import yaml_text


def read_versioned(path: str, fmt: str, version: int = 1) -> Dict:
    """safe_load of `path`; ValueError naming the file and field unless it is `fmt`, version `version`."""
    doc = yaml_text.load_file(path, ValueError, 'a model file')
    if not isinstance(doc, dict) or doc.get('format') != fmt:
        raise ValueError(f"{path}: field 'format' is not '{fmt}'")
    if doc.get('version') != version:
        raise ValueError(f"{path}: field 'version' is {doc.get('version')!r}, this reader knows version {version}")
    return doc


def write_atomically(path: str, text: str) -> None:
    """Writes through a temporary file and a rename, so a reader never sees half a model."""
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, path)
