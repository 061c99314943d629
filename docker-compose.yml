# `docker compose up --scale worker=3`: Redis, the API on :8000, and N workers sharing the model and
# data volumes (a model a worker trains is served by the API without a restart).
x-oraclenet-env: &oraclenet-env
  REDIS_URL: redis://redis:6379/0
  ORACLENET_MODELS_DIR: /srv/models
  ORACLENET_DATA_DIR: /srv/data

services:
  redis:
    image: redis:7-alpine
    restart: unless-stopped
    volumes:
      - redis:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 10

  api:
    build: .
    image: oraclenet-service
    command: ["uvicorn", "service.app:create_app", "--factory", "--host", "0.0.0.0", "--port", "8000"]
    environment: *oraclenet-env
    ports:
      - "8000:8000"
    volumes:
      - models:/srv/models
      - data:/srv/data
    depends_on:
      redis:
        condition: service_healthy
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request, sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/health', timeout=4).status == 200 else 1)"]
      interval: 30s
      timeout: 5s
      start_period: 20s
      retries: 3

  worker:
    image: oraclenet-service
    build: .
    command: ["python", "-m", "workers"]
    environment: *oraclenet-env
    volumes:
      - models:/srv/models
      - data:/srv/data
    depends_on:
      redis:
        condition: service_healthy
    restart: unless-stopped
    healthcheck:
      disable: true

volumes:
  models:
  data:
  redis:
