#include "koopman/models/GramShare.h"

namespace koopman {

namespace {
thread_local const GramShareScope* currentScope = nullptr;
} // namespace

const Vector& SharedGram::eigenvalues(const std::function<Vector()>& compute) const {
    std::call_once(once_, [&] { eigenvalues_ = compute(); });
    return eigenvalues_;
}

void GramShare::expect(const std::string& key, int users) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_[key].usersLeft += users;
}

std::shared_ptr<const SharedGram>
GramShare::take(const std::string& key, const std::function<bool(const SharedGram&)>& fits) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end())
        return nullptr;
    std::shared_ptr<const SharedGram> gram = it->second.gram;
    if (gram && !fits(*gram))
        gram.reset();
    // The last user takes the entry with it: a sweep holds a Gram only while fits of its
    // key are still to come.
    it->second.usersLeft -= 1;
    if (it->second.usersLeft <= 0)
        entries_.erase(it);
    if (gram)
        ++reused_;
    return gram;
}

void GramShare::store(const std::string& key, std::shared_ptr<const SharedGram> gram) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end() || it->second.gram) // no user left, or a twin stored it first
        return;
    it->second.gram = std::move(gram);
    ++stored_;
}

int GramShare::stored() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stored_;
}

int GramShare::reused() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return reused_;
}

GramShareScope::GramShareScope(GramShare* share, std::string key)
    : share_(share), key_(std::move(key)), outer_(currentScope) {
    currentScope = share_ ? this : outer_;
}

GramShareScope::~GramShareScope() {
    currentScope = outer_;
}

const GramShareScope* GramShareScope::current() {
    return currentScope;
}

} // namespace koopman
