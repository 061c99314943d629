"""The core's error hierarchy. Each error carries a machine-readable `code` the service maps to HTTP."""

from __future__ import annotations


class OracleNetError(Exception):
    code = "ORACLENET_ERROR"

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


class SpecError(OracleNetError, ValueError):
    """An environment spec that does not validate."""

    code = "INVALID_SPEC"


class QueryError(OracleNetError, ValueError):
    """A start or goal that cannot be planned for. `code` follows MoveIt's error-code names."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


class ModelNotTrained(OracleNetError):
    code = "MODEL_NOT_TRAINED"


class ArtifactError(OracleNetError):
    """A dataset or checkpoint that is missing, corrupt, or made for another spec."""

    code = "ARTIFACT_INVALID"


class UnknownEnvironment(OracleNetError):
    code = "UNKNOWN_ENVIRONMENT"


class EnvironmentExists(OracleNetError):
    code = "ENVIRONMENT_EXISTS"


class BuiltinEnvironment(OracleNetError):
    """Built-in environments ship with the package and cannot be replaced or deleted."""

    code = "BUILTIN_ENVIRONMENT"
