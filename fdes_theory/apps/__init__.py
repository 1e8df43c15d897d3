"""The thesis's applications: each chapter's controllers as pure functions."""
