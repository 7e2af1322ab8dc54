# The documentation site: built from docs/ on every push and pull request (nitpicky,
# warnings as errors, every gallery example run), published to GitHub Pages from main
# (https://auvopt.github.io/auvopt/). In the repository's settings, Pages must have
# "GitHub Actions" as its source.
name: docs

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: docs-${{ github.ref }}
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 30
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
          cache: pip
      - name: Install auvopt with the docs extra
        run: python -m pip install ".[docs]"
      - name: Build the site
        env:
          MPLBACKEND: Agg
        run: sphinx-build -n -W --keep-going -b html docs docs/_build/html
      - uses: actions/upload-pages-artifact@v3
        with:
          path: docs/_build/html

  deploy:
    if: github.event_name == 'push' && github.ref == 'refs/heads/main'
    needs: build
    runs-on: ubuntu-latest
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
