# OracleNet Service: one image for the API (default CMD) and the workers (`python -m workers`).
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    ORACLENET_MODELS_DIR=/srv/models \
    ORACLENET_DATA_DIR=/srv/data \
    MPLBACKEND=Agg \
    NUMBA_CACHE_DIR=/tmp/numba-cache

WORKDIR /app

# Dependencies first (cached while only the code changes). requirements.txt pins torch==2.13.0; the
# extra index serves its CPU build, so no multi-GB CUDA wheel is pulled in.
COPY requirements.txt ./
RUN pip install --extra-index-url https://download.pytorch.org/whl/cpu -r requirements.txt

COPY pyproject.toml ./
COPY oraclenet ./oraclenet
COPY runtime ./runtime
COPY service ./service
COPY workers ./workers
RUN pip install --no-deps --no-build-isolation . \
    && useradd --create-home --uid 10001 --user-group oraclenet \
    && mkdir -p /srv/models /srv/data \
    && python -c "from oraclenet.kernels import compile_kernels; compile_kernels()" \
    && chown -R oraclenet:oraclenet /srv /tmp/numba-cache

# The shipped models of the built-in environments: a new named volume starts as a copy of them.
COPY --chown=oraclenet:oraclenet models /srv/models

USER oraclenet
VOLUME ["/srv/models", "/srv/data"]
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import urllib.request, sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/health', timeout=4).status == 200 else 1)"]

CMD ["uvicorn", "service.app:create_app", "--factory", "--host", "0.0.0.0", "--port", "8000"]
